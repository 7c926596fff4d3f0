// vsonar detect: one frame through the vision pipeline (SPEC §4): the JSON of
// the rays in view and their objects, and the Figure-1 overlay.
#include <iostream>

#include "command.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/vision.hpp"

namespace vsonar::tools {
namespace {

struct DetectArgs {
  ConfigArgs config;
  ImageArgs image;
  std::string input;
  std::string json;
  std::string overlay;
};

void runDetect(const DetectArgs& args) {
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  const Config& config = loaded.config;
  const ColorTable table = loadTableOrThrow(config);
  const io::YuvImage image = readImageOrThrow(args.input, args.image);
  Result<VisionPipeline> pipeline = VisionPipeline::create(config, table);
  if (!pipeline) throw RuntimeError(pipeline.error());
  VisionFrame frame;
  if (Status s = pipeline->process(image.view(), frame); !s) {
    throw RuntimeError(args.input + ": " + s.error());
  }
  warnIfNoFloorInView(frame, config);
  const std::string json =
      io::visionJson(pipeline->geometry(), frame, config.objects, config.scan.angleIncrementRad());
  if (!args.overlay.empty()) {
    const io::RgbImage overlay = io::drawOverlay(io::toRgb(image), pipeline->geometry(), frame,
                                                 config.objects, io::overlayScale(image.width()));
    orThrow(io::writePng(args.overlay, overlay));
  }
  if (!args.json.empty()) orThrow(io::writeFileAtomic(args.json, json));
  if (args.json.empty() && args.overlay.empty()) {
    std::cout << json;
    return;
  }
  int in_view = 0, found = 0;
  for (int k = 0; k < frame.numRays(); ++k) {
    in_view += frame.ray(k).in_view;
    for (int t = 0; t < frame.numTypes(); ++t) found += frame.at(k, t).valid;
  }
  std::ostream& say = summaryStream({args.json, args.overlay});
  say << args.input << ": " << in_view << " rays in view, " << found << " detections\n";
  if (!args.json.empty()) say << "wrote " << args.json << "\n";
  if (!args.overlay.empty()) say << "wrote " << args.overlay << "\n";
}

}  // namespace

void addDetectCommand(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "detect",
      "Run the vision pipeline on one image: ranges of the objects on every scan line in view "
      "(JSON, to stdout unless --json/--overlay) and the scan lines drawn on the image");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--image", args->input, "Input image")->required();
  cmd->add_option("--json", args->json, "Write the detections as JSON");
  cmd->add_option("--overlay", args->overlay,
                  "Write a PNG of the image with scan lines and detections (the paper's Figure 1)");
  cmd->callback([args] { runDetect(*args); });
}

}  // namespace vsonar::tools
