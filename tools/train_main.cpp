// vsonar train: a colour table from labelled example images (SPEC §4, §2.2).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/labels.hpp"
#include "vsonar/training.hpp"

namespace vsonar::tools {
namespace {

struct TrainArgs {
  ConfigArgs config;
  ImageArgs image;
  std::vector<std::string> images;
  std::vector<std::string> labels;
  std::vector<std::string> datasets;  // folders of NAME.png + NAME_labels.png
  std::string floor_region;
  std::string floor_class;
  std::vector<std::string> regions;  // CLASS=x1,y1,...
  std::string output;
  std::string col_output;
};

std::string percent(double part, double whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", whole > 0 ? 100.0 * part / whole : 0.0);
  return buf;
}

// Every NAME.png (or .jpg) with a NAME_labels.png beside it, by name.
void addDatasetPairs(const std::string& dir, std::vector<std::string>& images,
                     std::vector<std::string>& labels) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw RuntimeError(dir + ": not a folder");
  std::vector<std::string> found;
  for (const fs::directory_entry& d : fs::directory_iterator(dir, ec)) {
    const fs::path p = d.path();
    const std::string ext = p.extension().string(), stem = p.stem().string();
    if (!d.is_regular_file() || (ext != ".png" && ext != ".jpg" && ext != ".jpeg")) continue;
    if (stem.size() >= 7 && stem.compare(stem.size() - 7, 7, "_labels") == 0) continue;
    if (fs::is_regular_file(p.parent_path() / (stem + "_labels.png"))) found.push_back(p.string());
  }
  if (found.empty()) throw RuntimeError(dir + ": no NAME.png with NAME_labels.png to train on");
  std::sort(found.begin(), found.end());
  for (const std::string& f : found) {
    images.push_back(f);
    labels.push_back(
        (fs::path(f).parent_path() / (fs::path(f).stem().string() + "_labels.png")).string());
  }
}

void runTrain(const TrainArgs& given) {
  if (given.images.empty() && given.datasets.empty())
    throw UsageError("give the examples: --image (with --labels or --floor-region) or --dataset");
  if (given.labels.size() != given.images.size() &&
      !(given.labels.empty() && !given.floor_region.empty())) {
    throw UsageError("give one --labels mask per --image (got " +
                     std::to_string(given.images.size()) + " images and " +
                     std::to_string(given.labels.size()) + " masks), or none with --floor-region");
  }
  if (!given.datasets.empty() && given.labels.empty() && !given.images.empty())
    throw UsageError(
        "--dataset folders come with their masks: give --labels for every --image too");
  TrainArgs args = given;
  for (const std::string& d : given.datasets) addDatasetPairs(d, args.images, args.labels);
  std::vector<Point2> polygon;
  if (!args.floor_region.empty()) {
    Result<std::vector<Point2>> parsed = parsePolygon(args.floor_region);
    if (!parsed) throw UsageError("--floor-region: " + parsed.error());
    polygon = *parsed;
  }
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  const Config& config = loaded.config;
  const ColorOptions& colors = config.colors;
  if (colors.classes.empty()) {
    throw UsageError("no colour classes: define colors.classes or colors.col in the config");
  }
  int floor_id = -1;
  if (!polygon.empty()) {
    std::string floor_name = args.floor_class;
    if (floor_name.empty()) {
      if (config.objects.floor_classes.empty()) {
        throw UsageError(
            "--floor-region needs --floor-class or objects.floor_classes in the config");
      }
      floor_name = config.objects.floor_classes.front();
    }
    floor_id = classId(colors, floor_name);
    if (floor_id < 0) throw UsageError("--floor-class: class '" + floor_name + "' is not defined");
  }

  // --region CLASS=POLYGON: examples of any class from image regions.
  std::vector<std::pair<std::uint8_t, std::vector<Point2>>> regions;
  for (const std::string& r : args.regions) {
    const std::size_t eq = r.find('=');
    if (eq == std::string::npos)
      throw UsageError("--region '" + r + "': expected CLASS=x1,y1,x2,y2,...");
    const int id = classId(colors, r.substr(0, eq));
    if (id < 0) throw UsageError("--region: class '" + r.substr(0, eq) + "' is not defined");
    Result<std::vector<Point2>> parsed = parsePolygon(r.substr(eq + 1));
    if (!parsed) throw UsageError("--region: " + parsed.error());
    regions.emplace_back(static_cast<std::uint8_t>(id), *parsed);
  }

  const int num_classes = static_cast<int>(colors.classes.size());
  ColorExamples examples(num_classes);
  const bool progress = stderrIsTty();
  for (std::size_t i = 0; i < args.images.size(); ++i) {
    if (progress) {
      std::cerr << "\rtrain: reading image " << (i + 1) << "/" << args.images.size() << std::flush;
    }
    const io::YuvImage image = readImageOrThrow(args.images[i], args.image);
    LabelImage labels;
    if (!args.labels.empty()) {
      const io::RgbImage mask = orThrow(io::readRgbImage(args.labels[i]));
      if (mask.width != image.width() || mask.height != image.height()) {
        throw RuntimeError(args.labels[i] + ": mask is " + std::to_string(mask.width) + "x" +
                           std::to_string(mask.height) + " but its image " + args.images[i] +
                           " is " + std::to_string(image.width()) + "x" +
                           std::to_string(image.height()));
      }
      labels = labelsFromMask(mask.rgb.data(), mask.width, mask.height, colors.classes);
    } else {
      labels.width = image.width();
      labels.height = image.height();
      labels.ids.assign(static_cast<std::size_t>(labels.width) * labels.height, kNoLabel);
    }
    if (floor_id >= 0) fillPolygon(labels, polygon, static_cast<std::uint8_t>(floor_id));
    for (const auto& [id, poly] : regions) fillPolygon(labels, poly, id);
    orThrow(examples.addLabelled(image.view(), labels.ids.data(), labels.width));
  }
  if (progress) std::cerr << "\r\033[K" << std::flush;

  if (examples.total() <= 0) {
    std::string known;
    for (const ColorClass& c : colors.classes) {
      known += (known.empty() ? "" : ", ") + c.name + " (" + std::to_string(c.display_rgb[0]) +
               " " + std::to_string(c.display_rgb[1]) + " " + std::to_string(c.display_rgb[2]) +
               ")";
    }
    throw RuntimeError("no example pixels: no mask pixel has the display_rgb of a class [" + known +
                       "] and no --floor-region was given");
  }

  const ColorTable table = orThrow(trainColorTable(examples, colors));

  io::TmFile file;
  file.table = table;
  orThrow(io::writeTmFile(args.output, file));
  if (!args.col_output.empty()) {
    orThrow(io::writeFileAtomic(args.col_output, io::serializeCol(io::colEntries(colors.classes))));
  }

  std::cout << "trained on " << args.images.size() << " image(s), "
            << static_cast<long long>(examples.total()) << " example pixels:";
  for (int c = 0; c < num_classes; ++c) {
    if (examples.total(c) > 0) {
      std::cout << " " << colors.classes[c].name << " "
                << static_cast<long long>(examples.total(c));
    }
  }
  std::cout << "\nwrote " << args.output << " (" << ColorTable::kSize << " boxes:";
  const std::vector<int> boxes = table.boxCounts();
  for (std::size_t c = 0; c < boxes.size(); ++c) {
    if (boxes[c] > 0) {
      std::cout << " " << colors.classes[c].name << " " << percent(boxes[c], ColorTable::kSize);
    }
  }
  std::cout << ")\n";
  if (!args.col_output.empty()) std::cout << "wrote " << args.col_output << "\n";
}

}  // namespace

void addTrainCommand(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand(
      "train",
      "Train a colour table (.tm) from example images and label masks painted in the classes' "
      "display_rgb (other mask colours are ignored), as the paper's section II");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--image", args->images, "Example image (repeatable)")->take_all();
  cmd->add_option("--labels", args->labels, "Label mask PNG for the --image at the same position")
      ->take_all();
  cmd->add_option("--floor-region", args->floor_region,
                  "Polygon x1,y1,x2,y2,x3,y3,... (pixels) known to be free floor in every image; "
                  "its pixels become examples of the floor class");
  cmd->add_option(
         "--region", args->regions,
         "CLASS=x1,y1,x2,y2,x3,y3,...: the pixels of this polygon are examples of CLASS in "
         "every image (repeatable; applied after --labels and --floor-region)")
      ->type_name("CLASS=POLYGON")
      ->take_all();
  cmd->add_option("--dataset", args->datasets,
                  "A folder of labelled frames: every NAME.png with its NAME_labels.png (what "
                  "vsonar dataset writes; repeatable)")
      ->check(CLI::ExistingDirectory)
      ->allow_extra_args(false);
  cmd->add_option("--floor-class", args->floor_class,
                  "Class for --floor-region (default: the first of objects.floor_classes)");
  cmd->add_option("-o,--output", args->output, "Output table, Tekkotsu/CMVision .tm")->required();
  cmd->add_option("--col", args->col_output, "Also write the classes as a CMVision .col file");
  cmd->callback([args] { runTrain(*args); });
}

}  // namespace vsonar::tools
