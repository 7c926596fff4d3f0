// vsonar classify: every pixel drawn in its class colour (SPEC §4).
#include <iostream>

#include "command.hpp"
#include "vsonar/io/vision_io.hpp"

namespace vsonar::tools {
namespace {

struct ClassifyArgs {
  ConfigArgs config;
  ImageArgs image;
  std::string input;
  std::string output;
  std::string picture;
};

void runClassify(const ClassifyArgs& args) {
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  requireFolderOf(args.output);
  if (!args.picture.empty()) requireFolderOf(args.picture);
  const ColorOptions& colors = loaded.config.colors;
  const ColorTable table = loadTableOrThrow(loaded.config);
  const io::YuvImage image = readImageOrThrow(args.input, args.image);
  std::vector<std::uint8_t> labels(static_cast<std::size_t>(image.width()) * image.height());
  orThrow(classifyImage(table, image.view(), labels.data(), image.width()));
  orThrow(io::writePng(args.output,
                       io::renderLabels(labels, image.width(), image.height(), colors.classes)));
  if (!args.picture.empty()) {
    orThrow(io::writePng(args.picture,
                         io::drawSegmentation(io::toRgb(image), labels, colors.classes,
                                              io::overlayScale(image.width()))));
  }

  std::vector<long long> counts(colors.classes.size(), 0);
  for (std::uint8_t id : labels) ++counts[id];
  std::ostream& say = summaryStream({args.output});
  say << "wrote " << args.output << " (" << image.width() << "x" << image.height() << ":";
  for (std::size_t c = 0; c < counts.size(); ++c) {
    if (counts[c] > 0) {
      say << " " << colors.classes[c].name << " "
                << (100 * counts[c] + static_cast<long long>(labels.size()) / 2) /
                       static_cast<long long>(labels.size())
                << "%";
    }
  }
  say << ")\n";
  if (!args.picture.empty()) say << "wrote " << args.picture << " (the image beside its classes, with a legend)\n";
}

}  // namespace

void addClassifyCommand(CLI::App& app) {
  auto args = std::make_shared<ClassifyArgs>();
  CLI::App* cmd =
      app.add_subcommand("classify",
                         "Segment an image with the colour table of colors.table; write a PNG with "
                         "every pixel in its class's display_rgb");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--image", args->input, "Input image")->required();
  cmd->add_option("-o,--output", args->output,
                  "Segmented PNG to write: every pixel in its class's display_rgb, the image's "
                  "own size")
      ->required();
  cmd->add_option("--picture", args->picture,
                  "Also a PNG to look at: the image beside its classes, scaled up as detect's "
                  "overlay (to at least 640 px wide), with a legend of the classes and their "
                  "share of the pixels");
  cmd->callback([args] { runClassify(*args); });
}

}  // namespace vsonar::tools
