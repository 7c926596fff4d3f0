#include "command.hpp"

#include <cstdio>
#include <iostream>

#include "cli_parse.hpp"

#include <filesystem>

#include <unistd.h>

#include "vsonar/angles.hpp"
#include "vsonar/io/tm_file.hpp"

namespace vsonar::tools {

void addConfigOptions(CLI::App& command, ConfigArgs& args) {
  // No CLI11 file check: a missing or unreadable config is a runtime error
  // (exit 1, README), named by the loader.
  command.add_option("--config", args.path,
                     "Robot config YAML (default: config/robocup_aibo.yaml, the paper's AIBO on "
                     "the RoboCup field, as for every command)");
  command
      .add_option("--set", args.sets,
                  "Override one config key, VALUE in YAML syntax (repeatable), e.g. "
                  "--set camera.pose.rpy=[0,0.35,0]")
      ->type_name("KEY.PATH=VALUE")
      ->take_all()
      ->allow_extra_args(false);  // one value each: `--set k=v DIR` leaves DIR positional
}

void addImageOptions(CLI::App& command, ImageArgs& args) {
  command
      .add_option("--format", args.format,
                  "Input pixel format: auto (by extension), rgb (PNG/JPEG), yuv-png (Y,U,V stored "
                  "in R,G,B as Tekkotsu does), yuyv, uyvy, nv12 (raw, need --size)")
      ->capture_default_str();
  command.add_option("--size", args.size, "Size of raw frames, WIDTHxHEIGHT (e.g. 640x480)");
}

io::LoadedConfig loadConfigOrThrow(const ConfigArgs& args) {
  io::ConfigErrorKind kind = io::ConfigErrorKind::kNone;
  // One default for every command: the RoboCup preset (issue 16; the built-in
  // defaults have no colour classes, so train, detect and eval had nothing).
  const std::string path = args.path.empty() ? defaultPresetPath() : args.path;
  Result<io::LoadedConfig> loaded = io::loadConfig(path, args.sets, &kind);
  if (!loaded) {
    if (kind == io::ConfigErrorKind::kUsage) throw UsageError(loaded.error());
    throw RuntimeError(loaded.error());
  }
  return std::move(loaded).value();
}

ParsedImageArgs parseImageArgs(const ImageArgs& args) {
  Result<io::ImageFileFormat> format = io::parseImageFileFormat(args.format);
  if (!format) throw UsageError("--format: " + format.error());
  ParsedImageArgs out;
  out.format = *format;
  if (!args.size.empty()) {
    Result<io::ImageSize> parsed = parseImageSize(args.size);
    if (!parsed) throw UsageError("--size: " + parsed.error());
    out.size = *parsed;
  }
  return out;
}

io::YuvImage readImageOrThrow(const std::string& path, const ImageArgs& args) {
  const ParsedImageArgs parsed = parseImageArgs(args);
  return orThrow(io::readImage(path, parsed.format, parsed.size));
}

std::ostream& summaryStream(std::initializer_list<std::string> outputs) {
  for (const std::string& o : outputs)
    if (o == "-" || o == "/dev/stdout" || o == "/proc/self/fd/1") return std::cerr;
  return std::cout;
}

void checkCameraAboveFloor(const Config& config) {
  const double z = config.camera.pose.xyz[2];
  if (!(z > 0.0))
    throw RuntimeError("camera.pose.xyz: the camera is at height " + std::to_string(z) +
                       " m, at or below the floor: it sees none of it");
}

bool warnIfNoFloorInView(const VisionFrame& frame, const Config& config) {
  for (int k = 0; k < frame.numRays(); ++k)
    if (frame.ray(k).in_view) return false;
  const auto& p = config.camera.pose;
  char text[320];
  std::snprintf(text, sizeof text,
                "vsonar: warning: no scan line meets the floor in view: the camera at height "
                "%.3g m with pitch %.3g degrees (camera.pose; positive looks down) sees no floor "
                "within scan.max_range_m %.3g m; every ray says nothing was seen\n",
                p.xyz[2], p.rpy[1] / kDeg, config.scan.max_range_m);
  std::fputs(text, stderr);
  return true;
}

ColorTable loadTableOrThrow(const Config& config) {
  const ColorOptions& colors = config.colors;
  if (colors.table.empty()) {
    throw UsageError(
        "no colour table: set colors.table in the config or pass --set colors.table=FILE.tm");
  }
  if (colors.classes.empty()) {
    throw UsageError("no colour classes: define colors.classes or colors.col in the config");
  }
  return orThrow(io::loadColorTable(config));
}

std::string defaultPresetPath() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share/vsonar/config/robocup_aibo.yaml";
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return std::string(VSONAR_SOURCE_CONFIG_DIR) + "/robocup_aibo.yaml";
}

CameraInfo cameraInfoAtSize(const CameraInfo& info, int width, int height) {
  if (info.image_width == width && info.image_height == height) return info;
  const Result<CameraIntrinsics> k = toIntrinsics(info);
  if (!k) throw RuntimeError(k.error());
  CameraInfo out = toCameraInfo(scaledIntrinsics(*k, width, height));
  out.camera_name = info.camera_name;
  out.distortion_model = info.distortion_model;
  return out;
}

bool stderrIsTty() { return ::isatty(STDERR_FILENO) == 1; }

OutputFolder::OutputFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(dir);
  while (p.has_parent_path() && !p.has_filename()) p = p.parent_path();  // "out/"
  if (fs::is_directory(p, ec)) return;
  if (fs::exists(fs::symlink_status(p, ec)))
    throw RuntimeError(dir + ": exists and is not a folder");
  // The folders that are not there at all (not even as a link), deepest first:
  // the only ones removed again on failure.
  for (fs::path q = p; !q.empty(); q = q.parent_path()) {
    const fs::file_status st = fs::symlink_status(q, ec);
    if (st.type() != fs::file_type::not_found) break;
    made_.push_back(q.string());
    if (!q.has_parent_path() || q.parent_path() == q) break;
  }
  fs::create_directories(p, ec);
  if (ec) {
    const std::string why = ec.message();
    for (const std::string& m : made_) fs::remove(m, ec);  // only the empty ones go
    made_.clear();
    throw RuntimeError(dir + ": cannot create the folder: " + why);
  }
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  for (const std::string& m : made_)
    if (std::filesystem::is_empty(m, ec)) std::filesystem::remove(m, ec);
}

void requireFolderOf(const std::string& file) {
  namespace fs = std::filesystem;
  if (file == "-") return;
  std::error_code ec;
  const fs::path p(file);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw RuntimeError(file + ": folder " + dir.string() + " does not exist");
}

}  // namespace vsonar::tools
