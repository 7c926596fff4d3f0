// vsonar train: a colour table from labelled example images (SPEC §4, §2.2).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli_parse.hpp"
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
  std::vector<std::string> datasets;       // folders of NAME.png + NAME_labels.png
  std::vector<std::string> floor_regions;  // polygons
  std::string floor_class;
  std::vector<std::string> regions;  // CLASS=x1,y1,...
  // Which --image each region follows (-1: none, so every image), by parse order.
  std::vector<int> floor_region_image, region_image;
  std::string init_table;
  std::string output;
  std::string col_output;
};

// A polygon of example pixels of one class, for one image or every one.
struct ClassRegion {
  std::uint8_t class_id;
  std::vector<Point2> polygon;
  int image;          // index into the images, -1: every image
  std::string given;  // the option as given, for errors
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

// The labels of image i: its mask (or nothing), then the regions that apply
// to it, floor first, in the order given.
LabelImage labelsFor(const TrainArgs& args, std::size_t i, const io::YuvImage& image,
                     const ColorOptions& colors, const std::vector<ClassRegion>& regions) {
  LabelImage labels;
  if (!args.labels.empty()) {
    const io::RgbImage mask = orThrow(io::readRgbImage(args.labels[i]));
    if (mask.width != image.width() || mask.height != image.height()) {
      throw RuntimeError(args.labels[i] + ": mask is " + std::to_string(mask.width) + "x" +
                         std::to_string(mask.height) + " but its image " + args.images[i] + " is " +
                         std::to_string(image.width()) + "x" + std::to_string(image.height()));
    }
    labels = labelsFromMask(mask.rgb.data(), mask.width, mask.height, colors.classes);
  } else {
    labels.width = image.width();
    labels.height = image.height();
    labels.ids.assign(static_cast<std::size_t>(labels.width) * labels.height, kNoLabel);
  }
  for (const ClassRegion& r : regions) {
    if (r.image >= 0 && r.image != static_cast<int>(i)) continue;
    if (fillPolygon(labels, r.polygon, r.class_id) == 0) {
      throw UsageError(r.given + ": covers no pixel of " + args.images[i] + " (" +
                       std::to_string(image.width()) + "x" + std::to_string(image.height()) +
                       "; points are pixels x,y from the top left)");
    }
  }
  return labels;
}

// The training images' pixels counted per table box, overall and per label,
// gathered while the examples are read, so that what each class claims is
// known once the table is trained without reading the images again.
struct PixelBoxes {
  explicit PixelBoxes(int num_classes)
      : labelled(static_cast<std::size_t>(num_classes), std::vector<double>(ColorTable::kSize)),
        all(ColorTable::kSize) {}
  void add(const ImageView& view, const LabelImage& labels) {
    for (int v = 0; v < view.height; ++v) {
      for (int u = 0; u < view.width; ++u) {
        const Yuv p = pixelAt(view, u, v);
        const int b = ColorTable::index(p.y, p.u, p.v);
        const std::uint8_t l = labels.ids[static_cast<std::size_t>(v) * labels.width + u];
        all[b] += 1;
        if (l < labelled.size()) labelled[l][b] += 1;
      }
    }
    ++images;
  }
  std::vector<std::vector<double>> labelled;  // [label][box]
  std::vector<double> all;                    // [box]
  std::size_t images = 0;
};

// What each class claims, on the training images and in the table.
void printClaims(const PixelBoxes& px, const Config& config, const ColorTable& table) {
  const ColorOptions& colors = config.colors;
  const int n = static_cast<int>(colors.classes.size());
  // labelled[c][d]: pixels labelled c that the table calls d; claimed[d]: all pixels called d.
  std::vector<std::vector<double>> labelled(n, std::vector<double>(n, 0.0));
  std::vector<double> claimed(n, 0.0);
  double pixels = 0;
  for (int b = 0; b < ColorTable::kSize; ++b) {
    const int d = table.data()[b];
    pixels += px.all[b];
    if (d >= n) continue;
    claimed[d] += px.all[b];
    for (int c = 0; c < n; ++c) labelled[c][d] += px.labelled[c][b];
  }
  std::cout << "on the training images (" << px.images << "), each class claims:\n";
  const std::vector<double> grey = greyAxisShares(table, n);
  const std::vector<int> boxes = table.boxCounts();
  for (int c = 0; c < n; ++c) {
    double own = 0;
    for (int d = 0; d < n; ++d) own += labelled[c][d];
    if (own == 0 && claimed[c] == 0) continue;
    std::cout << "  " << colors.classes[c].name << ": " << percent(claimed[c], pixels)
              << " of all pixels";
    if (own > 0) {
      std::cout << "; of its " << static_cast<long long>(own) << " labelled, "
                << percent(labelled[c][c], own) << " right";
      int worst = -1;
      for (int d = 0; d < n; ++d) {
        if (d != c && (worst < 0 || labelled[c][d] > labelled[c][worst])) worst = d;
      }
      if (worst >= 0 && labelled[c][worst] > 0) {
        std::cout << ", " << percent(labelled[c][worst], own) << " as "
                  << colors.classes[worst].name;
      }
    }
    std::cout << "\n";
  }
  // A floor class that claims most of grey or of the table swallows what is not floor.
  std::cout << std::flush;
  for (const std::string& f : config.objects.floor_classes) {
    const int c = classId(colors, f);
    const double table_share =
        c < static_cast<int>(boxes.size()) ? double(boxes[c]) / ColorTable::kSize : 0.0;
    if (grey[c] > 0.5 || table_share > 0.5) {
      std::cerr << "warning: floor class '" << f << "' wins " << percent(grey[c], 1.0)
                << " of the grey axis and " << percent(table_share, 1.0)
                << " of the table: it will also claim obstacles (grey, dark, white ones). "
                   "Give examples of what is not floor (--region unknown=POLYGON, or label them "
                   "in the masks), or narrow its shade_min/shade_max\n";
    }
  }
}

// What CLI11 cannot check of the arguments: examples given, and one mask per
// image unless regions label them.
void checkTrainArgs(const TrainArgs& given) {
  if (given.images.empty() && given.datasets.empty())
    throw UsageError("give the examples: --image (with --labels or --floor-region) or --dataset");
  if (given.labels.size() != given.images.size() &&
      !(given.labels.empty() && (!given.floor_regions.empty() || !given.regions.empty()))) {
    throw UsageError("give one --labels mask per --image (got " +
                     std::to_string(given.images.size()) + " images and " +
                     std::to_string(given.labels.size()) +
                     " masks), or none with --floor-region / --region");
  }
  if (!given.datasets.empty() && given.labels.empty() && !given.images.empty())
    throw UsageError(
        "--dataset folders come with their masks: give --labels for every --image too");
}

// --floor-region and --region CLASS=POLYGON: examples from image regions,
// for the --image they follow, or every image when given before any.
std::vector<ClassRegion> parseRegions(const TrainArgs& args, const Config& config) {
  const ColorOptions& colors = config.colors;
  std::vector<ClassRegion> regions;
  for (std::size_t i = 0; i < args.floor_regions.size(); ++i) {
    std::string floor_name = args.floor_class;
    if (floor_name.empty()) {
      if (config.objects.floor_classes.empty()) {
        throw UsageError(
            "--floor-region needs --floor-class or objects.floor_classes in the config");
      }
      floor_name = config.objects.floor_classes.front();
    }
    const int id = classId(colors, floor_name);
    if (id < 0) throw UsageError("--floor-class: class '" + floor_name + "' is not defined");
    Result<std::vector<Point2>> parsed = parsePolygon(args.floor_regions[i]);
    if (!parsed) throw UsageError("--floor-region: " + parsed.error());
    regions.push_back({static_cast<std::uint8_t>(id), *parsed,
                       i < args.floor_region_image.size() ? args.floor_region_image[i] : -1,
                       "--floor-region " + args.floor_regions[i]});
  }
  for (std::size_t i = 0; i < args.regions.size(); ++i) {
    const std::string& r = args.regions[i];
    const std::size_t eq = r.find('=');
    if (eq == std::string::npos)
      throw UsageError("--region '" + r + "': expected CLASS=x1,y1,x2,y2,...");
    const int id = classId(colors, r.substr(0, eq));
    if (id < 0) throw UsageError("--region: class '" + r.substr(0, eq) + "' is not defined");
    Result<std::vector<Point2>> parsed = parsePolygon(r.substr(eq + 1));
    if (!parsed) throw UsageError("--region: " + parsed.error());
    regions.push_back({static_cast<std::uint8_t>(id), *parsed,
                       i < args.region_image.size() ? args.region_image[i] : -1,
                       "--region " + r});
  }
  return regions;
}

// The table to add to (--init-table): each of its boxes that a class holds is
// one example of that class, so it stays where the new examples do not outweigh it.
void addInitTable(const std::string& path, const ColorOptions& colors, ColorExamples& examples) {
  const int num_classes = static_cast<int>(colors.classes.size());
  const io::TmFile init = orThrow(io::readTmFile(path));
  const int unknown = unknownClassId(colors);
  for (int b = 0; b < ColorTable::kSize; ++b) {
    const int c = init.table.data()[b];
    if (c == unknown) continue;
    if (c >= num_classes) {
      throw RuntimeError(path + ": class id " + std::to_string(c) + " is not one of the config's " +
                         std::to_string(num_classes) + " classes");
    }
    examples.add(c, ColorTable::boxCentre(b));
  }
}

// Every image's labelled pixels as examples (and counted per table box);
// returns the images that gave none.
std::vector<std::string> addImages(const TrainArgs& args, const ColorOptions& colors,
                                   const std::vector<ClassRegion>& regions, ColorExamples& examples,
                                   PixelBoxes& pixel_boxes) {
  const bool progress = stderrIsTty();
  std::vector<std::string> empty_images;
  for (std::size_t i = 0; i < args.images.size(); ++i) {
    if (progress) {
      std::cerr << "\rtrain: reading image " << (i + 1) << "/" << args.images.size() << std::flush;
    }
    const io::YuvImage image = readImageOrThrow(args.images[i], args.image);
    const LabelImage labels = labelsFor(args, i, image, colors, regions);
    if (std::all_of(labels.ids.begin(), labels.ids.end(),
                    [](std::uint8_t id) { return id == kNoLabel; })) {
      empty_images.push_back(args.images[i]);
    }
    orThrow(examples.addLabelled(image.view(), labels.ids.data(), labels.width));
    pixel_boxes.add(image.view(), labels);
  }
  if (progress) std::cerr << "\r\033[K" << std::flush;
  return empty_images;
}

// No example pixels at all is an error (naming the colours a mask must use);
// images without examples are warned of once training goes ahead.
void checkExamples(const ColorExamples& examples, const ColorOptions& colors,
                   const std::vector<std::string>& empty_images) {
  if (examples.total() <= 0) {
    std::string known;
    for (const ColorClass& c : colors.classes) {
      known += (known.empty() ? "" : ", ") + c.name + " (" + std::to_string(c.display_rgb[0]) +
               " " + std::to_string(c.display_rgb[1]) + " " + std::to_string(c.display_rgb[2]) +
               ")";
    }
    throw RuntimeError("no example pixels: no mask pixel has the display_rgb of a class [" + known +
                       "] and no --floor-region or --region was given");
  }
  for (const std::string& image : empty_images) {
    std::cerr << "warning: " << image
              << ": no examples (no mask, and no --floor-region or --region applies to it)\n";
  }
}

// The examples per class and the table's boxes per class.
void printTrained(const TrainArgs& args, const ColorExamples& examples, const ColorTable& table,
                  const ColorOptions& colors) {
  const int num_classes = static_cast<int>(colors.classes.size());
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

void runTrain(const TrainArgs& given) {
  checkTrainArgs(given);
  TrainArgs args = given;
  for (const std::string& d : given.datasets) addDatasetPairs(d, args.images, args.labels);
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  // Both outputs or neither: their folders are checked before any work.
  requireFolderOf(args.output);
  if (!args.col_output.empty()) requireFolderOf(args.col_output);
  const Config& config = loaded.config;
  const ColorOptions& colors = config.colors;
  if (colors.classes.empty()) {
    throw UsageError("no colour classes: define colors.classes or colors.col in the config");
  }
  const std::vector<ClassRegion> regions = parseRegions(args, config);

  const int num_classes = static_cast<int>(colors.classes.size());
  ColorExamples examples(num_classes);
  if (!args.init_table.empty()) addInitTable(args.init_table, colors, examples);
  PixelBoxes pixel_boxes(num_classes);
  const std::vector<std::string> empty_images =
      addImages(args, colors, regions, examples, pixel_boxes);
  checkExamples(examples, colors, empty_images);

  const ColorTable table = orThrow(trainColorTable(examples, colors));

  io::TmFile file;
  file.table = table;
  orThrow(io::writeTmFile(args.output, file));
  if (!args.col_output.empty()) {
    orThrow(io::writeFileAtomic(args.col_output, io::serializeCol(io::colEntries(colors.classes))));
  }
  printTrained(args, examples, table, colors);
  printClaims(pixel_boxes, config, table);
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
  CLI::Option* image_opt =
      cmd->add_option("--image", args->images, "Example image (repeatable)")->take_all();
  cmd->add_option("--labels", args->labels, "Label mask PNG for the --image at the same position")
      ->take_all();
  CLI::Option* floor_opt =
      cmd->add_option("--floor-region", args->floor_regions,
                      "Polygon x1,y1,x2,y2,x3,y3,... (pixels) of free floor: its pixels become "
                      "examples of the floor class, in the --image it follows, or in every image "
                      "when given before any --image (repeatable; --dataset frames come after "
                      "every --image)");
  CLI::Option* region_opt =
      cmd->add_option("--region", args->regions,
                      "CLASS=x1,y1,x2,y2,x3,y3,...: the pixels of this polygon are examples of "
                      "CLASS, in the --image it follows, or in every image when given before any "
                      "(repeatable; applied after --labels and --floor-region). --region "
                      "unknown=... gives examples of what is not floor")
          ->type_name("CLASS=POLYGON");
  cmd->add_option("--dataset", args->datasets,
                  "A folder of labelled frames: every NAME.png with its NAME_labels.png (what "
                  "vsonar dataset writes; repeatable)")
      ->check(CLI::ExistingDirectory)
      ->allow_extra_args(false);
  cmd->add_option("--floor-class", args->floor_class,
                  "Class for --floor-region (default: the first of objects.floor_classes)");
  cmd->add_option("-o,--output", args->output, "Output table, Tekkotsu/CMVision .tm")->required();
  cmd->add_option("--col", args->col_output, "Also write the classes as a CMVision .col file");
  cmd->add_option("--init-table", args->init_table,
                  "Add the examples to this existing table (.tm of the same classes): each box it "
                  "gives a class counts as one example of that class")
      ->check(CLI::ExistingFile);
  cmd->callback([args, cmd, image_opt, floor_opt, region_opt] {
    // Which --image each region follows: parse_order holds one entry per value.
    int image = -1;
    args->floor_region_image.clear();
    args->region_image.clear();
    for (const CLI::Option* o : cmd->parse_order()) {
      if (o == image_opt) ++image;
      if (o == floor_opt) args->floor_region_image.push_back(image);
      if (o == region_opt) args->region_image.push_back(image);
    }
    runTrain(*args);
  });
}

}  // namespace vsonar::tools
