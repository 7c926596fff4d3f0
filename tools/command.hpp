// What every vsonar subcommand shares: --config / --set, loading the config and
// the colour table, and the error kinds that become exit codes (SPEC §4):
// UsageError → 2, RuntimeError → 1, each printed as one line on stderr.
#pragma once

#include <CLI/CLI.hpp>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/objects.hpp"

namespace vsonar::tools {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct RuntimeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ConfigArgs {
  std::string path;
  std::vector<std::string> sets;
};

// Adds --config FILE and repeatable --set key.path=VALUE.
void addConfigOptions(CLI::App& command, ConfigArgs& args);

// Input image options: --format and --size.
struct ImageArgs {
  std::string format = "auto";
  std::string size;
};
void addImageOptions(CLI::App& command, ImageArgs& args);

struct ParsedImageArgs {
  io::ImageFileFormat format = io::ImageFileFormat::kAuto;
  std::optional<io::ImageSize> size;
};
// --format and --size checked, or a UsageError.
ParsedImageArgs parseImageArgs(const ImageArgs& args);

// The effective config, or a UsageError / RuntimeError.
io::LoadedConfig loadConfigOrThrow(const ConfigArgs& args);

// Reads an input image as ImageArgs say, or throws.
io::YuvImage readImageOrThrow(const std::string& path, const ImageArgs& args);

// The table named by colors.table, checked against the classes, or throws.
ColorTable loadTableOrThrow(const Config& config);

// For commands that render the camera's view (sim, dataset): a camera at or
// below the floor sees none of it, which is said plainly (not "training has no
// example pixels" after the fact).
void checkCameraAboveFloor(const Config& config);

// A warning on stderr when no scan line of a frame met the floor in view (the
// camera looks above the horizon, or the scan's range ends before the view
// starts): every ray says "nothing seen". Returns whether it warned.
bool warnIfNoFloorInView(const VisionFrame& frame, const Config& config);

// Where a command's summary lines ("wrote ...") go: stdout, or stderr when one
// of its outputs is standard output itself ("-", /dev/stdout), so as not to
// mix them into the output.
std::ostream& summaryStream(std::initializer_list<std::string> outputs);

// The output policy of every command (README, "Commands"): a folder a
// command writes into (sim -o, dataset -o, eval's overlays, detect's overlays
// of several images) is made, with its parents, when missing; a file it writes
// (run -o, detect --json, train -o, ...) goes into a folder that exists, and
// naming a missing one is an error that writes nothing.
//
// OutputFolder makes DIR; unless keep() is called, the destructor removes again
// the folders it made that are still empty (a command that fails leaves no
// empty folder behind; the files it wrote stay).
class OutputFolder {
 public:
  explicit OutputFolder(const std::string& dir);  // throws RuntimeError
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  void keep() { made_.clear(); }

 private:
  std::vector<std::string> made_;  // deepest first
};

// Throws RuntimeError "FILE: folder DIR does not exist" unless the folder FILE
// goes into exists ("-", standard output, has none).
void requireFolderOf(const std::string& file);

// True when stderr is a terminal (progress is shown only then).
bool stderrIsTty();

// The camera of `info` at another image size (scaledIntrinsics: the same
// horizontal field of view), or `info` itself at its own size; throws on a bad one.
CameraInfo cameraInfoAtSize(const CameraInfo& info, int width, int height);

// Unwraps a Result or throws RuntimeError with its message.
template <class T>
T orThrow(Result<T> r) {
  if (!r) throw RuntimeError(r.error());
  return std::move(r).value();
}
inline void orThrow(const Status& s) {
  if (!s) throw RuntimeError(s.error());
}

// Subcommands: each adds itself to the app and runs when chosen.
void addTrainCommand(CLI::App& app);
void addTrainMaskCommand(CLI::App& app);
void addClassifyCommand(CLI::App& app);
void addDatasetCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addDetectCommand(CLI::App& app);
void addPrintConfigCommand(CLI::App& app);
void addRunCommand(CLI::App& app);
void addSimCommand(CLI::App& app);

// The shipped RoboCup preset (installed share/vsonar/config, else the source tree),
// for commands that work without --config.
std::string defaultPresetPath();

}  // namespace vsonar::tools
