// vsonar detect: frames through the vision pipeline (SPEC §4): the JSON of the
// rays in view and their objects, and the Figure-1 overlay. One image as
// before; several (--image repeated, or a folder) in one process, as JSON
// lines and a folder of overlays.
#include <filesystem>
#include <iostream>
#include <set>

#include "command.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/stream_io.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::tools {
namespace {

namespace fs = std::filesystem;

struct DetectArgs {
  ConfigArgs config;
  ImageArgs image;
  std::vector<std::string> inputs;
  std::string json;
  std::string overlay;
  int overlay_scale = 0;  // 0: io::overlayScale
  int every_nth_ray = 1;
  bool detections_only = false;
  bool no_ranges = false;
};

// The images: each --image, a folder standing for its image files by name.
std::vector<std::string> expandInputs(const std::vector<std::string>& inputs, bool& several) {
  std::vector<std::string> out;
  several = inputs.size() > 1;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (!fs::is_directory(in, ec)) {
      out.push_back(in);
      continue;
    }
    several = true;
    const std::vector<std::string> files = orThrow(io::listImageFiles(in));
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

struct Counts {
  int in_view = 0, found = 0;
};

Counts count(const VisionFrame& frame) {
  Counts c;
  for (int k = 0; k < frame.numRays(); ++k) {
    c.in_view += frame.ray(k).in_view;
    for (int t = 0; t < frame.numTypes(); ++t) c.found += frame.at(k, t).valid;
  }
  return c;
}

void runDetect(const DetectArgs& args) {
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  const Config& config = loaded.config;
  const ColorTable table = loadTableOrThrow(config);
  bool several = false;
  const std::vector<std::string> inputs = expandInputs(args.inputs, several);
  // Several images: --overlay is a folder (made with its parents if missing,
  // as every command's output folders) of NAME.png, one per image; no two the
  // same, none an input.
  if (!several && !args.overlay.empty()) requireFolderOf(args.overlay);
  std::vector<std::string> overlays;
  std::optional<OutputFolder> overlay_folder;
  if (several && !args.overlay.empty()) {
    fs::path dir = fs::path(args.overlay).lexically_normal();
    if (!dir.has_filename()) dir = dir.parent_path();  // "overlays/"
    std::error_code ec;
    std::set<std::string> inputs_seen, outputs_seen;
    for (const std::string& in : inputs)
      inputs_seen.insert(fs::weakly_canonical(in, ec).string());
    for (const std::string& in : inputs) {
      const fs::path out = dir / (fs::path(in).stem().string() + ".png");
      const std::string key = fs::weakly_canonical(out, ec).string();
      if (inputs_seen.count(key) > 0)
        throw UsageError("--overlay " + args.overlay + ": " + out.string() +
                         " would replace the input image " + in);
      if (!outputs_seen.insert(key).second)
        throw UsageError("--overlay " + args.overlay + ": two images would both become " +
                         out.string() + " (the same name)");
      overlays.push_back(out.string());
    }
    overlay_folder.emplace(dir.string());  // removed again if no overlay gets into it
  }
  // After the overlays' folder: the JSON may go into it.
  if (!args.json.empty()) requireFolderOf(args.json);
  Result<VisionPipeline> pipeline = VisionPipeline::create(config, table);
  if (!pipeline) throw RuntimeError(pipeline.error());
  VisionFrame frame;
  std::string lines;
  Counts total;
  bool warned = false;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string& input = inputs[i];
    if (several && stderrIsTty())
      std::cerr << "\rdetect: image " << (i + 1) << "/" << inputs.size() << std::flush;
    const io::YuvImage image = readImageOrThrow(input, args.image);
    if (Status s = pipeline->process(image.view(), frame); !s) {
      throw RuntimeError(input + ": " + s.error());
    }
    if (!warned) warned = warnIfNoFloorInView(frame, config);  // once
    const Counts c = count(frame);
    total.in_view += c.in_view;
    total.found += c.found;
    lines += io::visionJson(pipeline->geometry(), frame, config.objects,
                            config.scan.angleIncrementRad(), several, several ? input : "");
    if (!args.overlay.empty()) {
      io::OverlayOptions drawn;
      drawn.every_nth_ray = args.every_nth_ray;
      drawn.detections_only = args.detections_only;
      drawn.ranges = !args.no_ranges;
      const int scale = args.overlay_scale > 0 ? args.overlay_scale : io::overlayScale(image.width());
      const io::RgbImage overlay = io::drawOverlay(io::toRgb(image), pipeline->geometry(), frame,
                                                   config.objects, scale, drawn);
      orThrow(io::writePng(several ? overlays[i] : args.overlay, overlay));
    }
  }
  if (several && stderrIsTty()) std::cerr << "\r\033[K" << std::flush;
  // The JSON (lines) whole, once every image went through.
  if (!args.json.empty()) orThrow(io::writeFileAtomic(args.json, lines));
  if (overlay_folder) overlay_folder->keep();
  if (args.json.empty() && args.overlay.empty()) {
    std::cout << lines;
    return;
  }
  std::ostream& say = summaryStream({args.json, args.overlay});
  if (several) {
    say << inputs.size() << " images: " << total.in_view << " rays in view, " << total.found
        << " detections\n";
    if (!args.json.empty()) say << "wrote " << args.json << " (one JSON line per image)\n";
    if (!args.overlay.empty())
      say << "wrote " << inputs.size() << " overlays to " << args.overlay << "\n";
  } else {
    say << inputs.front() << ": " << total.in_view << " rays in view, " << total.found
        << " detections\n";
    if (!args.json.empty()) say << "wrote " << args.json << "\n";
    if (!args.overlay.empty()) say << "wrote " << args.overlay << "\n";
  }
}

}  // namespace

void addDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "detect",
      "Run the vision pipeline on images: ranges of the objects on every scan line in view "
      "(JSON, to stdout unless --json/--overlay) and the scan lines drawn on the image. Several "
      "images (--image repeated, or a folder) go through one pipeline: one JSON line per image, "
      "each with its \"image\", and --overlay a folder of DIR/NAME.png");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--image", args->inputs, "Input image, or a folder of them (repeatable)")
      ->required();
  cmd->add_option("--json", args->json,
                  "Write the detections as JSON (one JSON line per image for several)");
  cmd->add_option("--overlay", args->overlay,
                  "Write a PNG of the image with scan lines and detections (the paper's Figure "
                  "1): the image scaled up (nearest neighbour) by the smallest integer that makes "
                  "it at least 640 pixels wide (4 at 176x144, 1 from 640 up), scan lines light "
                  "where the floor was seen and dark behind the first obstacle, each detection a "
                  "dot in its type's colour with its range (m) beside it where there is room; for "
                  "several images, a folder of them (made if missing)");
  cmd->add_option("--overlay-scale", args->overlay_scale,
                  "Scale the overlay by this integer instead (1..16)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--overlay-every", args->every_nth_ray,
                  "Draw every Nth scan line in view (detections on all of them)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_flag("--overlay-detections-only", args->detections_only,
                "Draw the detections only, no scan lines");
  cmd->add_flag("--overlay-no-ranges", args->no_ranges, "No range beside the detections");
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace vsonar::tools
