// vsonar eval: the vision pipeline scored against the truth of a dataset folder
// (SPEC §4, docs/dataset.md): the scenes of `vsonar dataset` (NAME.json), or a
// user's own images with hand-labelled masks (NAME.png + NAME_labels.png).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <regex>

#include "command.hpp"
#include "vsonar/angles.hpp"
#include "vsonar/evaluation.hpp"
#include "vsonar/io/dataset_io.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/labels.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::tools {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  ConfigArgs config;
  std::string dir;
  std::string output;
  bool overlay = false;
  std::string overlay_dir;
  std::string image_suffix;
  std::string labels_suffix = "_labels";
  std::vector<std::string> label_colors;
  double tolerance = 0.10;
};

// One scene to score: where its files are and (datasets) its camera and truth.
struct EvalScene {
  std::string name;
  std::string image;
  std::string labels;  // may be absent in a dataset
  bool from_dataset = false;
  CameraInfo camera_info;
  Eigen::Isometry3d robot_T_camera = Eigen::Isometry3d::Identity();
  SceneTruth truth;
};

bool isImageName(const std::string& f) {
  std::string e = fs::path(f).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string degrees(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", std::round(radToDeg(rad) * 1e4) / 1e4);
  return b;
}

// A JSON of the folder that is an earlier `vsonar eval`'s result, not a scene.
bool isEvalResult(const std::string& dir, const std::string& f) {
  if (fs::path(f).extension() != ".json") return false;
  const Result<std::string> text = io::readFileBytes(dir + "/" + f);
  return text && io::looksLikeEvalResult(*text);
}

// The scenes of a dataset folder: every NAME.json of `vsonar dataset`.
std::vector<EvalScene> datasetScenes(const std::string& dir, const Config& config,
                                     const std::vector<std::string>& files) {
  std::vector<EvalScene> out;
  for (const std::string& f : files) {
    if (fs::path(f).extension() != ".json" || isEvalResult(dir, f)) continue;
    const std::string path = dir + "/" + f;
    const io::DatasetScene s =
        orThrow(io::parseDatasetScene(orThrow(io::readFileBytes(path)), path));
    orThrow(io::checkSameClasses(s.classes, config.colors, path));
    // The truth is per ray of the scan it was made with: score the same rays.
    const double step = config.scan.angleIncrementRad();
    if (std::abs(s.angle_increment_rad - step) > 1e-5)
      throw RuntimeError(path + ": its rays are every " + degrees(s.angle_increment_rad) +
                         " degrees, the config's scan.angle_increment_deg is " + degrees(step) +
                         " (--set scan.angle_increment_deg=" + degrees(s.angle_increment_rad) +
                         ")");
    EvalScene e;
    e.name = fs::path(f).stem().string();
    e.image = dir + "/" + s.image;
    e.labels = dir + "/" + s.labels;
    e.from_dataset = true;
    e.camera_info = s.camera_info;
    e.robot_T_camera = orThrow(poseFromXyzRpy(s.xyz, s.rpy));
    e.truth = s.truth;
    if (!fs::is_regular_file(e.image))
      throw RuntimeError(path + ": its image " + e.image + " is missing");
    out.push_back(std::move(e));
  }
  // An image with its labels but no JSON in a dataset folder: a scene lost its truth.
  for (const std::string& f : files) {
    if (!isImageName(f) || endsWith(fs::path(f).stem().string(), "_labels")) continue;
    const std::string stem = fs::path(f).stem().string();
    const bool has_labels =
        std::find(files.begin(), files.end(), stem + "_labels.png") != files.end();
    const bool has_json = std::find(files.begin(), files.end(), stem + ".json") != files.end();
    if (has_labels && !has_json)
      throw RuntimeError(dir + "/" + stem + ".json: missing (the folder holds " + f +
                         " and its labels)");
  }
  return out;
}

// Image + mask pairs: NAME<image_suffix>.png|jpg and NAME<labels_suffix>.png.
std::vector<EvalScene> labelledScenes(const std::string& dir, const EvalArgs& args,
                                      const std::vector<std::string>& files) {
  std::vector<EvalScene> out;
  for (const std::string& f : files) {
    if (!isImageName(f)) continue;
    const std::string stem = fs::path(f).stem().string();
    if (endsWith(stem, args.labels_suffix) && !args.labels_suffix.empty()) continue;
    if (!endsWith(stem, args.image_suffix)) continue;
    const std::string name = stem.substr(0, stem.size() - args.image_suffix.size());
    const std::string labels = name + args.labels_suffix + ".png";
    if (std::find(files.begin(), files.end(), labels) == files.end()) continue;
    EvalScene e;
    e.name = name;
    e.image = dir + "/" + f;
    e.labels = dir + "/" + labels;
    out.push_back(std::move(e));
  }
  return out;
}

// Mask colours → class ids: --label-color CLASS=R,G,B, else the classes' display_rgb.
std::map<std::array<std::uint8_t, 3>, std::uint8_t> labelColours(const EvalArgs& args,
                                                                 const ColorOptions& colors) {
  std::map<std::array<std::uint8_t, 3>, std::uint8_t> map;
  if (args.label_colors.empty()) {
    for (std::size_t i = 0; i < colors.classes.size(); ++i)
      map[colors.classes[i].display_rgb] = static_cast<std::uint8_t>(i);
    return map;
  }
  static const std::regex form(R"(^([^=]+)=(\d{1,3}),(\d{1,3}),(\d{1,3})$)");
  for (const std::string& a : args.label_colors) {
    std::smatch m;
    if (!std::regex_match(a, m, form))
      throw UsageError("--label-color: expected CLASS=R,G,B, got '" + a + "'");
    const int id = classId(colors, m[1]);
    if (id < 0) throw UsageError("--label-color: no class '" + m[1].str() + "' in the config");
    std::array<std::uint8_t, 3> rgb{};
    for (int k = 0; k < 3; ++k) {
      const int v = std::stoi(m[static_cast<std::size_t>(k) + 2]);
      if (v > 255) throw UsageError("--label-color: " + a + ": values are 0..255");
      rgb[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(v);
    }
    map[rgb] = static_cast<std::uint8_t>(id);
  }
  return map;
}

// The mask as class ids; a colour no class has is an error naming the pixel.
std::vector<std::uint8_t> readMask(
    const std::string& path, int width, int height,
    const std::map<std::array<std::uint8_t, 3>, std::uint8_t>& colours) {
  const io::RgbImage mask = orThrow(io::readRgbImage(path));
  if (mask.width != width || mask.height != height)
    throw RuntimeError(path + ": labels are " + std::to_string(mask.width) + "x" +
                       std::to_string(mask.height) + " but the image is " + std::to_string(width) +
                       "x" + std::to_string(height));
  std::vector<std::uint8_t> ids(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::array<std::uint8_t, 3> c{mask.rgb[3 * i], mask.rgb[3 * i + 1], mask.rgb[3 * i + 2]};
    const auto it = colours.find(c);
    if (it == colours.end())
      throw RuntimeError(path + ": pixel (" + std::to_string(i % width) + ", " +
                         std::to_string(i / width) + ") has colour " + std::to_string(c[0]) + "," +
                         std::to_string(c[1]) + "," + std::to_string(c[2]) +
                         ", which no class has (classes' display_rgb, or --label-color)");
    ids[i] = it->second;
  }
  return ids;
}

class Pipelines {
 public:
  Pipelines(const Config& config, const ColorTable& table) : config_(config), table_(table) {}
  // The pipeline of a camera (made once per distinct camera_info).
  VisionPipeline& of(const CameraInfo& info, const std::string& origin) {
    std::string key = std::to_string(info.image_width) + "x" + std::to_string(info.image_height) +
                      " " + info.distortion_model;
    for (const RosMatrix* m : {&info.camera_matrix, &info.distortion_coefficients}) {
      for (double v : m->data) {
        char b[40];
        std::snprintf(b, sizeof b, " %.17g", v);
        key += b;
      }
    }
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    Config c = config_;
    c.camera.camera_info = info;
    Result<VisionPipeline> p = VisionPipeline::create(c, table_);
    if (!p) throw RuntimeError(origin + ": " + p.error());
    return cache_.emplace(key, std::move(p).value()).first->second;
  }

 private:
  const Config& config_;
  const ColorTable& table_;
  std::map<std::string, VisionPipeline> cache_;
};

struct Scored {
  SceneScore score;
  SceneTruth truth;  // as scored (label truth is made from the pipeline's scan lines)
};

// Runs the pipeline on one scene and scores it; `frame` and the pipeline are
// left as they were for pictures.
Scored scoreScene(const EvalScene& e, const Config& config, Pipelines& pipelines,
                  const Scorer& scorer,
                  const std::map<std::array<std::uint8_t, 3>, std::uint8_t>& colours,
                  VisionFrame& frame, VisionPipeline*& used, io::YuvImage& image) {
  image = orThrow(io::readImage(e.image, io::ImageFileFormat::kRgb));
  // A labelled frame of another size than the config's camera: that camera at its size.
  const CameraInfo info =
      e.from_dataset ? e.camera_info
                     : cameraInfoAtSize(config.camera.camera_info, image.width(), image.height());
  VisionPipeline& pipeline = pipelines.of(info, e.image);
  const Eigen::Isometry3d pose = e.from_dataset ? e.robot_T_camera : pipeline.configuredPose();
  if (Status s = pipeline.process(image.view(), pose, frame); !s)
    throw RuntimeError(e.image + ": " + s.error());
  used = &pipeline;
  Scored out;
  if (e.from_dataset) {
    out.truth = e.truth;
  } else {
    const std::vector<std::uint8_t> ids =
        readMask(e.labels, image.width(), image.height(), colours);
    out.truth = truthFromLabels(pipeline.geometry(), ids.data(), image.width(), config.colors,
                                config.objects);
  }
  out.score = scorer.score(e.name, pipeline.geometry(), frame, out.truth, &pipeline.runs());
  return out;
}

void runEval(const EvalArgs& args) {
  if (!(args.tolerance > 0 && args.tolerance < 1))
    throw UsageError("--tolerance must be in (0, 1)");
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  // -o's folder before any work, unless --overlay makes it (its eval_overlays/).
  if (!args.output.empty() && !(args.overlay && args.overlay_dir.empty()))
    requireFolderOf(args.output);
  const Config& config = loaded.config;
  const ColorTable table = loadTableOrThrow(config);
  const auto colours = labelColours(args, config.colors);
  std::error_code ec;
  if (!fs::is_directory(args.dir, ec)) throw RuntimeError(args.dir + ": not a folder");
  std::vector<std::string> files;
  for (const fs::directory_entry& d : fs::directory_iterator(args.dir, ec))
    if (d.is_regular_file()) files.push_back(d.path().filename().string());
  std::sort(files.begin(), files.end());
  // A dataset folder: a scene JSON, or a JSON beside an image of its name (a
  // scene whose JSON is broken). Other JSON files do not make a label folder one.
  const bool dataset = std::any_of(files.begin(), files.end(), [&](const std::string& f) {
    if (fs::path(f).extension() != ".json" || isEvalResult(args.dir, f)) return false;
    const std::string stem = fs::path(f).stem().string();
    if (std::find(files.begin(), files.end(), stem + ".png") != files.end()) return true;
    const Result<std::string> text = io::readFileBytes(args.dir + "/" + f);
    return text && io::looksLikeDatasetScene(*text);
  });
  const std::vector<EvalScene> scenes =
      dataset ? datasetScenes(args.dir, config, files) : labelledScenes(args.dir, args, files);
  if (scenes.empty())
    throw RuntimeError(args.dir + ": no scenes (neither NAME.json of vsonar dataset nor NAME" +
                       args.image_suffix + ".png with NAME" + args.labels_suffix + ".png)");

  EvalOptions eval_options;
  eval_options.match_tolerance = args.tolerance;
  const Scorer scorer = orThrow(Scorer::create(config, eval_options));
  Pipelines pipelines(config, table);
  std::vector<SceneScore> scores;
  std::vector<SceneTruth> truths;
  const bool tty = stderrIsTty();
  VisionFrame frame;
  io::YuvImage image;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    VisionPipeline* used = nullptr;
    Scored s = scoreScene(scenes[i], config, pipelines, scorer, colours, frame, used, image);
    scores.push_back(std::move(s.score));
    truths.push_back(std::move(s.truth));
    if (tty) std::fprintf(stderr, "\rvsonar eval: scene %zu/%zu", i + 1, scenes.size());
  }
  if (tty) std::fprintf(stderr, "\r\033[K");
  const EvalSummary summary = summarize(scores);

  const std::string out = args.output.empty() ? args.dir + "/eval.json" : args.output;
  const std::vector<std::pair<std::string, std::string>> meta = {
      {"dataset", args.dir},
      {"truth", dataset ? "dataset" : "labels"},
      {"config", loaded.path},
      {"table", config.colors.table}};
  // Pictures first (they may fail on a full disk); eval.json last, whole.
  std::string overlay_dir;
  std::optional<OutputFolder> overlays;
  if (args.overlay || !args.overlay_dir.empty()) {
    overlay_dir = args.overlay_dir.empty() ? fs::path(out).parent_path().string() + "/eval_overlays"
                                           : args.overlay_dir;
    if (fs::path(out).parent_path().empty() && args.overlay_dir.empty())
      overlay_dir = "eval_overlays";
    overlays.emplace(overlay_dir);  // made with its parents, as every command's folders
    // A previous eval's pictures go (the folder it marked as its own), no one else's.
    const std::string mark = overlay_dir + "/.vsonar-eval-overlays";
    if (fs::exists(mark)) {
      static const std::regex ours(R"(^\d{3,}_.*\.png$)");
      for (const fs::directory_entry& d : fs::directory_iterator(overlay_dir, ec))
        if (std::regex_match(d.path().filename().string(), ours)) fs::remove(d.path(), ec);
    }
    orThrow(io::writeFileAtomic(mark, "pictures of vsonar eval, worst scene first\n"));
    for (std::size_t rank = 0; rank < summary.worst.size(); ++rank) {
      const std::size_t i = static_cast<std::size_t>(summary.worst[rank]);
      VisionPipeline* used = nullptr;
      (void)scoreScene(scenes[i], config, pipelines, scorer, colours, frame, used, image);
      const io::RgbImage rgb = io::toRgb(image);
      const int scale = io::overlayScale(image.width());
      const io::RgbImage figure1 =
          io::drawOverlay(rgb, used->geometry(), frame, config.objects, scale);
      std::vector<std::uint8_t> classes(static_cast<std::size_t>(image.width()) * image.height());
      orThrow(classifyImage(table, image.view(), classes.data(), image.width()));
      const io::RgbImage segmented =
          io::renderLabels(classes, image.width(), image.height(), config.colors.classes);
      io::RgbImage truth_image = rgb;
      if (fs::is_regular_file(scenes[i].labels))
        truth_image = orThrow(io::readRgbImage(scenes[i].labels));
      char name[64];
      std::snprintf(name, sizeof name, "%03zu_", rank + 1);
      orThrow(io::writePng(overlay_dir + "/" + name + scenes[i].name + ".png",
                           io::drawEvalPanels(figure1, segmented, truth_image, scale,
                                              used->geometry(), truths[i], scores[i])));
      if (tty) std::fprintf(stderr, "\rvsonar eval: picture %zu/%zu", rank + 1, scenes.size());
    }
    if (tty) std::fprintf(stderr, "\r\033[K");
  }
  orThrow(io::writeFileAtomic(out, io::evalJson(summary, scores, meta, args.tolerance)));
  std::cout << io::evalTable(summary, scores);
  std::cout << "wrote " << out << "\n";
  if (!overlay_dir.empty())
    std::cout << "wrote " << scenes.size() << " pictures to " << overlay_dir
              << " (worst first: 001_*.png)\n";
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Score the vision pipeline (config + colors.table) on a folder of scenes: the scenes of "
      "vsonar dataset (NAME.json: the exact truth per ground ray), or images with hand-labelled "
      "masks (NAME.png + NAME_labels.png: the truth of a scan line is its first pixel whose class "
      "is not floor). Prints recall per kind, false obstacles, lines taken for obstacles and range "
      "errors; writes DIR/eval.json (docs/dataset.md)");
  addConfigOptions(*cmd, args->config);
  cmd->add_option("dir", args->dir, "The dataset folder")->required();
  cmd->add_option("-o,--output", args->output, "Where to write the JSON (default DIR/eval.json)");
  cmd->add_flag("--overlay", args->overlay,
                "Also draw every scene (Figure 1 with misses and false obstacles, the "
                "segmentation, the truth) into eval_overlays/ beside the JSON, worst first");
  cmd->add_option("--overlay-dir", args->overlay_dir, "Draw the pictures into this folder instead");
  cmd->add_option("--image-suffix", args->image_suffix,
                  "Label folders: images are NAME<suffix>.png|jpg (e.g. _1 for TORSO-21)");
  cmd->add_option("--labels-suffix", args->labels_suffix,
                  "Label folders: masks are NAME<suffix>.png")
      ->capture_default_str();
  cmd->add_option("--label-color", args->label_colors,
                  "Label folders: mask colour R,G,B means CLASS (repeatable; replaces the "
                  "classes' display_rgb), e.g. --label-color turf=254,254,254")
      ->type_name("CLASS=R,G,B")
      ->allow_extra_args(false);
  cmd->add_option("--tolerance", args->tolerance,
                  "A report within this share of a true object's range finds it")
      ->capture_default_str();
  cmd->callback([args] { runEval(*args); });
}

}  // namespace vsonar::tools
