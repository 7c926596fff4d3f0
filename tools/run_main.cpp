// vsonar run: a stream of frames through the sonar loop (VisualSonar: vision,
// the radial model, the wander behaviour; SPEC §4). Vision updates happen at
// the frames' stamps, motion updates at the odometry's; one JSON line per
// frame, and model.png (the paper's Figure 6) at the end.
//
// The JSON lines are a stream: each line is written whole and flushed, so a
// Ctrl-C, a camera that disappears or a crash keeps every line written so far.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <opencv2/core/utils/logger.hpp>

#include "command.hpp"
#include "serve.hpp"
#include "vsonar/io/run_io.hpp"
#include "vsonar/io/stream_io.hpp"
#include "vsonar/io/vision_io.hpp"
#include "vsonar/sonar.hpp"
#if VSONAR_WITH_BAG
#include "vsonar_ros/bag_input.hpp"
#endif

namespace vsonar::tools {
namespace {

namespace fs = std::filesystem;

// A ROS 1 bag's topics and frames (SPEC §4; docs/ros.md "Bags").
struct BagArgs {
  std::string image_topic, camera_info_topic;
  std::string base_frame = "base_footprint";
  std::string odom_frame = "odom";
  bool given = false;  // any of them on the command line
};

struct RunArgs {
  ConfigArgs config;
  ImageArgs image;
  std::string input;
  std::string poses;
  std::string odometry;
  std::string output;
  std::string model_png;
  double fps = 0.0;
  double pose_tolerance_s = 0.02;
  int max_frames = 0;
  BagArgs bag;
  ServeArgs serve;
};

std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop = true; }

// SIGINT / SIGTERM ask the loop to stop after the current frame; the previous
// handlers come back when the run ends.
class StopOnSignal {
 public:
  StopOnSignal() {
    g_stop = false;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopOnSignal() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Warnings go to stderr (the first few of each kind; all of them are in the
// JSON lines), clearing the progress line first.
class Reporter {
 public:
  explicit Reporter(bool tty) : tty_(tty) {}

  void warn(const std::string& kind, const std::string& message) {
    const int n = ++counts_[kind];
    if (n > kShown) return;
    clearProgress();
    std::cerr << "vsonar: warning: " << message;
    if (n == kShown) std::cerr << " (further '" << kind << "' warnings only in the output)";
    std::cerr << "\n";
  }
  int total() const {
    int n = 0;
    for (const auto& [kind, count] : counts_) n += count;
    return n;
  }

  void progress(int done, int total, double t) {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done > 1 && now - last_ < std::chrono::milliseconds(100) && done != total) return;
    last_ = now;
    const double secs = std::chrono::duration<double>(now - start_).count();
    const double rate = secs > 0 ? done / secs : 0.0;
    char line[160];
    if (total > 0) {
      const int width = 30, filled = static_cast<int>(width * static_cast<double>(done) / total);
      std::string bar(static_cast<std::size_t>(filled), '=');
      bar.resize(width, ' ');
      std::snprintf(line, sizeof line,
                    "\rvsonar run: [%s] %d/%d frames %3.0f%%  t = %.2f s  %.0f fps", bar.c_str(),
                    done, total, 100.0 * done / total, t, rate);
    } else {
      std::snprintf(line, sizeof line, "\rvsonar run: %d frames  t = %.2f s  %.0f fps", done, t,
                    rate);
    }
    std::cerr << line << std::flush;
    shown_ = true;
  }
  void clearProgress() {
    if (!shown_) return;
    std::cerr << "\r\033[K" << std::flush;
    shown_ = false;
  }

 private:
  static constexpr int kShown = 5;
  bool tty_;
  bool shown_ = false;
  std::map<std::string, int> counts_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

// OpenCV and FFmpeg print their own diagnostics; vsonar reports in one line.
void quietLibraries() {
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

// The recorded camera poses (the unusable ones said as warnings once the run
// starts) and odometry; empty when not given. A bag gives both from its tf:
// the odometry as samples, the camera pose per frame (`frame_pose`).
struct Recorded {
  std::vector<io::PoseSample> poses;
  std::vector<std::string> skipped_poses;
  std::vector<io::OdometrySample> odometry;
  std::string odometry_name;  // in the odometry's warnings: the file, or the bag's tf
  // The camera pose of the frame just read, or nothing with why not in the string.
  std::function<std::optional<Eigen::Isometry3d>(std::string&)> frame_pose;
};

Recorded readRecorded(const RunArgs& args) {
  Recorded r;
  if (!args.poses.empty()) {
    r.poses = io::usablePoses(orThrow(io::readPosesJsonl(args.poses)), args.poses, r.skipped_poses);
  }
  if (!args.odometry.empty()) r.odometry = orThrow(io::readOdometryCsv(args.odometry));
  r.odometry_name = fs::path(args.odometry).filename().string();
  return r;
}

// A ROS 1 bag: named .bag, or (with bag input built in) a file that starts as
// one, such as rosbag record's X.bag.active.
bool isBag(const std::string& input) {
  std::string ext = fs::path(input).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
#if VSONAR_WITH_BAG
  return ext == ".bag" || vsonar_ros::looksLikeBag(input);
#else
  return ext == ".bag";
#endif
}

// The stream of a bag, its camera_info in `config` and the sonar, its tf in
// `recorded`; what it found said on stderr.
std::unique_ptr<io::FrameSource> openBag(const RunArgs& args, Config& config, VisualSonar& sonar,
                                         Recorded& recorded) {
#if VSONAR_WITH_BAG
  vsonar_ros::BagOptions options;
  options.image_topic = args.bag.image_topic;
  options.camera_info_topic = args.bag.camera_info_topic;
  options.use_camera_info = args.bag.camera_info_topic != "none";
  options.base_frame = args.bag.base_frame;
  options.odom_frame = args.bag.odom_frame == "none" ? "" : args.bag.odom_frame;
  std::unique_ptr<vsonar_ros::BagSource> bag =
      orThrow(vsonar_ros::BagSource::open(args.input, options));
  for (const std::string& note : bag->notes()) std::cerr << "vsonar: " << args.input << ": " << note << "\n";
  if (const std::optional<CameraInfo>& info = bag->cameraInfo()) {
    config.camera.camera_info = *info;
    if (Status s = sonar.setCameraInfo(*info); !s) {
      throw RuntimeError(args.input + ": its camera_info: " + s.error() +
                         " (--camera-info-topic none: the config's)");
    }
  }
  recorded.odometry = bag->odometry();
  recorded.odometry_name = bag->odometryName();
  if (bag->hasCameraTf()) {
    const vsonar_ros::BagSource* b = bag.get();
    recorded.frame_pose = [b](std::string& why) {
      why = b->pose().no_camera_pose;
      return b->pose().robot_T_camera;
    };
  }
  return bag;
#else
  (void)config;
  (void)sonar;
  (void)recorded;
  throw RuntimeError(args.input +
                     ": a ROS bag, and this vsonar was built without bag input (it needs the ROS "
                     "packages and librosbag-storage-dev: make deps, then make build)");
#endif
}

// Where model.png goes: --model-png, else beside the output; empty for 'none'.
std::string modelPngPath(const RunArgs& args) {
  std::string model_png = args.model_png;
  if (model_png.empty()) {
    // Beside a file; a stream (-, a FIFO, /dev/stdout) has no folder: none.
    std::error_code ec;
    const fs::file_status st = fs::status(args.output, ec);
    // /dev/stdout redirected to a file is a file to stat(2), but no folder of the user's.
    const std::string out = args.output;
    const bool device = out.rfind("/dev/", 0) == 0 || out.rfind("/proc/", 0) == 0;
    if (out == "-" || device || fs::is_fifo(st) || fs::is_character_file(st) || fs::is_socket(st))
      return "";
    model_png = (fs::path(args.output).parent_path() / "model.png").string();
  }
  if (model_png == "none") model_png.clear();
  return model_png;
}

// The JSON lines' file: each line written whole with write(2), no buffer in
// between; a line that does not fit (a full disk) is cut off again, so the file
// ends with the last whole line. Closed on the way out if close() was not reached.
class LineFile {
 public:
  explicit LineFile(const std::string& path)
      : path_(path),
        fd_(path == "-" ? ::dup(STDOUT_FILENO)
                        : ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666)) {
    if (fd_ < 0) throw RuntimeError(path_ + ": cannot open for writing (" + std::strerror(errno) + ")");
  }
  ~LineFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;

  // `written`: the lines before this one, for the message.
  void write(const std::string& line, int written) {
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const std::string why = n < 0 ? std::strerror(errno) : "nothing written";
        // Back to the last whole line (a pipe or terminal cannot be cut: there
        // the reader sees the partial line end at the stream's end).
        // Only a file this opened (and emptied) is cut: stdout may be a file
        // that held other lines before.
        if (path_ != "-" && ::ftruncate(fd_, static_cast<off_t>(whole_bytes_)) == 0)
          ::lseek(fd_, static_cast<off_t>(whole_bytes_), SEEK_SET);
        throw RuntimeError(path_ + ": write failed after " + std::to_string(written) +
                           " lines (" + why + "); the file ends with the last whole line");
      }
      done += static_cast<std::size_t>(n);
    }
    whole_bytes_ += line.size();
  }
  void close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw RuntimeError(path_ + ": write failed (" + std::strerror(errno) + ")");
  }

 private:
  std::string path_;
  int fd_;
  std::size_t whole_bytes_ = 0;  // what the file holds: whole lines
};

// One frame's warnings: reported, and kept for its JSON line.
struct FrameWarnings {
  Reporter& report;
  std::vector<std::string> texts;
  void operator()(const std::string& kind, const std::string& text) {
    report.warn(kind, text);
    texts.push_back(text);
  }
};

// The odometry up to this frame's stamp, then the frame (the sonar loop holds
// samples for the frame they come before): with vision at its camera pose (the
// recorded one, else the config's), without when it is bad or has no pose.
void feedFrame(VisualSonar& sonar, const io::Frame& frame, io::FrameRead read,
               const Recorded& recorded, std::size_t& next_odometry, const RunArgs& args,
               FrameWarnings& warn) {
  const std::vector<io::OdometrySample>& odometry = recorded.odometry;
  while (next_odometry < odometry.size() && !(odometry[next_odometry].t > frame.t)) {
    const io::OdometrySample& s = odometry[next_odometry++];
    sonar.addOdometry(s.t, s.x, s.y, s.theta, s.line);
  }
  std::optional<Eigen::Isometry3d> pose;
  if (read == io::FrameRead::kFrame) {
    pose = sonar.pipeline().configuredPose();
    if (recorded.frame_pose) {
      std::string why;
      pose = recorded.frame_pose(why);
      if (!pose) warn("pose", frame.name + ": " + why + "; vision skipped");
    } else if (!args.poses.empty()) {
      pose = io::poseAt(recorded.poses, frame.t, args.pose_tolerance_s);
      if (!pose) {
        warn("pose", frame.name + ": no camera pose within " +
                         std::to_string(args.pose_tolerance_s) + " s of its stamp " +
                         std::to_string(frame.t) + " s; vision skipped");
      }
    }
  }
  if (pose) {
    sonar.addFrame(frame.t, frame.image.view(), *pose);
  } else {
    sonar.addFrameWithoutVision(frame.t);
  }
}

// The sonar loop's warnings of this frame, each named by what it is about.
void reportSonarWarnings(VisualSonar& sonar, const io::Frame& frame, const Recorded& recorded,
                         FrameWarnings& warn) {
  for (const SonarWarning& w : sonar.warnings()) {
    const char* kind = w.kind == SonarWarning::Kind::kVision ? "frame" : kindName(w.kind);
    warn(kind, io::sonarWarningText(w, frame.name, recorded.odometry_name));
  }
  sonar.clearWarnings();
}

// How the stream went.
struct StreamEnd {
  int written = 0, with_vision = 0;
  double last_t = 0.0;  // the last frame's stamp
  std::string lost;     // why a live camera was lost, if it was
  bool interrupted = false;
  std::string first_refusal;  // the first warning of a frame vision could not use
};

// The frames through the sonar loop, one JSON line each, until the stream
// ends, a camera is lost, a signal or --max-frames stops it.
StreamEnd streamFrames(const RunArgs& args, const Config& config, const Recorded& recorded,
                       VisualSonar& sonar, io::FrameSource& source, LineFile& out,
                       Reporter& report, LiveServer* view) {
  StreamEnd end;
  std::vector<double> scan;
  io::Frame frame;
  std::size_t next_odometry = 0;
  while (true) {
    if (g_stop) {
      end.interrupted = true;
      break;
    }
    if (args.max_frames > 0 && end.written >= args.max_frames) break;
    std::string message;
    const io::FrameRead read = source.next(frame, message);
    if (read == io::FrameRead::kEnd) {
      if (!message.empty()) report.warn("video", message);
      break;
    }
    if (read == io::FrameRead::kLost) {
      end.lost = message;
      break;
    }
    FrameWarnings warn{report, {}};
    if (read == io::FrameRead::kBadFrame) warn("frame", frame.name + ": " + message);
    const auto t0 = std::chrono::steady_clock::now();
    feedFrame(sonar, frame, read, recorded, next_odometry, args, warn);
    const double loop_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    reportSonarWarnings(sonar, frame, recorded, warn);
    if (sonar.lastFrameHadVision()) {
      // Once: a camera that sees no floor makes every line "nothing seen".
      // (The first frame: no progress line to clear yet.)
      if (end.with_vision == 0) warnIfNoFloorInView(sonar.vision(), config);
      ++end.with_vision;
    } else if (end.first_refusal.empty() && !warn.texts.empty()) {
      end.first_refusal = warn.texts.front();
    }
    io::RunRecord record = io::frameRecord(sonar, frame.index, frame.t, frame.name, scan);
    record.warnings = warn.texts;
    out.write(io::runJsonLine(record, config.objects) + "\n", end.written);
    ++end.written;
    end.last_t = frame.t;
    report.progress(end.written, source.frameCount(), frame.t);
    if (view != nullptr) {
      LiveServer::Frame f;
      f.index = frame.index;
      f.t = frame.t;
      f.name = frame.name;
      const io::RgbImage camera =
          read == io::FrameRead::kFrame ? io::toRgb(frame.image) : io::RgbImage{};
      f.camera = camera.rgb.empty() ? nullptr : &camera;
      f.loop_us = loop_us;
      f.warnings = std::move(warn.texts);
      f.figures = {{"frames_with_vision", end.with_vision}};
      view->frame(sonar, f, [] { return g_stop.load(); });
    }
  }
  return end;
}

void runRun(const RunArgs& args) {
  quietLibraries();
  if (args.max_frames < 0) throw UsageError("--max-frames must be >= 0");
  checkServeArgs(args.serve);
  if (!(args.pose_tolerance_s >= 0.0)) throw UsageError("--pose-tolerance must be >= 0");
  if (!(args.fps == 0.0 || (args.fps > 0.0 && args.fps <= 10000.0)))
    throw UsageError("--fps must lie in (0, 10000]");
  const ParsedImageArgs image_args = parseImageArgs(args.image);
  const bool bag = isBag(args.input);
  if (bag && (!args.poses.empty() || !args.odometry.empty())) {
    throw UsageError("--poses and --odometry are for videos and folders: a bag's come from its tf "
                     "(--base-frame, --odom-frame)");
  }
  if (bag && (args.fps > 0 || image_args.size || image_args.format != io::ImageFileFormat::kAuto)) {
    throw UsageError("--fps, --size and --format are for videos and folders: a bag's frames carry "
                     "their stamps, sizes and encodings");
  }
  if (!bag && args.bag.given) {
    throw UsageError("--image-topic, --camera-info-topic, --base-frame and --odom-frame are for a "
                     "ROS bag (--input FILE.bag)");
  }

  // Everything that can fail before the stream starts fails before the output exists.
  const io::LoadedConfig loaded = loadConfigOrThrow(args.config);
  Config config = loaded.config;  // a bag's camera_info replaces the config's
  const ColorTable table = loadTableOrThrow(config);
  // A gap of more than 2.5 frame periods (0.5 s at least) warns of dropped frames.
  SonarOptions sonar_options;
  if (args.fps > 0) sonar_options.max_frame_gap_s = std::max(0.5, 2.5 / args.fps);
  VisualSonar sonar = orThrow(VisualSonar::create(config, table, sonar_options));
  Recorded recorded = readRecorded(args);
  io::FrameSourceOptions source_options;
  source_options.fps = args.fps;
  source_options.format = image_args.format;
  source_options.size = image_args.size;
  // From here SIGINT/SIGTERM stop: the wait for a FIFO's writer, then the stream.
  StopOnSignal stop_on_signal;
  source_options.waiting = [](const std::string& m) { std::cerr << "vsonar: " << m << "\n"; };
  source_options.stop = [] { return g_stop.load(); };
  std::unique_ptr<io::FrameSource> source =
      bag ? openBag(args, config, sonar, recorded)
          : orThrow(io::FrameSource::open(args.input, source_options));
  // Both outputs' folders before the first frame (README, "Commands").
  requireFolderOf(args.output);
  const std::string model_png = modelPngPath(args);
  if (!model_png.empty()) requireFolderOf(model_png);

  LineFile out(args.output);
  // The view last: everything that can fail before the stream has.
  const std::unique_ptr<LiveServer> view = LiveServer::start(args.serve, config, "vsonar run");
  Reporter report(stderrIsTty());
  for (const std::string& m : recorded.skipped_poses) report.warn("pose file", m);
  const StreamEnd end =
      streamFrames(args, config, recorded, sonar, *source, out, report, view.get());
  report.clearProgress();
  out.close();

  if (!model_png.empty()) {
    // The last frame's scan and command with the model.
    std::vector<double> scan;
    sonar.scan(sonar.avoidMask(), scan);
    const WanderCommand command = sonar.command(end.last_t);
    io::ModelPictureOptions picture_options;
    picture_options.scan = &scan;
    picture_options.command = &command;
    const io::RgbImage picture =
        io::drawModel(sonar.model(), config.objects, end.last_t, config.model.too_old_s,
                      sonar.hasVision() ? &sonar.vision() : nullptr, picture_options);
    orThrow(io::writePng(model_png, picture));
  }
  // The summary goes beside the lines, not into them when they go to stdout.
  std::ostream& say = summaryStream({args.output});
  say << "wrote " << args.output << " (" << end.written << " frames, " << end.with_vision
      << " with vision, " << report.total() << " warnings)\n";
  if (!model_png.empty()) say << "wrote " << model_png << "\n";
  if (end.interrupted) say << "stopped by a signal after " << end.written << " frames\n";
  if (!end.lost.empty()) {
    throw RuntimeError(end.lost + "; the " + std::to_string(end.written) +
                       " frames before are in " + args.output);
  }
  // A stream of which vision could use nothing is a failure, not a run: the
  // wrong camera size, poses that match no frame (issue 16).
  if (end.with_vision == 0 && !end.interrupted) {
    throw RuntimeError(
        end.written == 0
            ? args.input + ": no frame in the stream"
            : "vision could use none of the " + std::to_string(end.written) + " frames of " +
                  args.input + (end.first_refusal.empty() ? "" : " (the first: " +
                                                                    end.first_refusal + ")") +
                  "; their lines are in " + args.output);
  }
}

}  // namespace

void addRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a stream (video file, image folder, V4L2 camera, FIFO or ROS 1 bag) through vision, "
      "the radial model and the wander behaviour: one JSON line per frame with the model, the "
      "REP-117 scan of the avoid set and the command; model.png (the paper's Figure 6) at the "
      "end. Ctrl-C stops cleanly, keeping every line written");
  addConfigOptions(*cmd, args->config);
  addImageOptions(*cmd, args->image);
  cmd->add_option("--input", args->input,
                  "A video file, a folder of images (sorted by name), /dev/videoN, a FIFO, or a "
                  "ROS 1 bag (FILE.bag: frames, camera_info, camera pose and odometry from the "
                  "bag; t = 0 at its first frame)")
      ->required();
  cmd->add_option("--poses", args->poses,
                  "Camera pose per frame: JSON lines {\"t\": s, \"xyz\": [..], \"rpy\": [..]} "
                  "(default: camera.pose of the config)");
  cmd->add_option(
      "--odometry", args->odometry,
      "Robot odometry: CSV t,x,y,theta (s, m, m, rad); without it the robot stands still");
  cmd->add_option("-o,--output", args->output, "The JSON lines, one per frame")->required();
  cmd->add_option("--model-png", args->model_png,
                  "Where to write the final model picture (default: model.png beside the "
                  "output; 'none' for no picture)");
  cmd->add_option("--fps", args->fps,
                  "Frame rate giving the stamps of a folder's frames (default 25) and of videos "
                  "without time stamps (default: the video's)");
  cmd->add_option("--pose-tolerance", args->pose_tolerance_s,
                  "A frame uses the pose with the nearest stamp within this many seconds")
      ->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames, "Stop after this many frames (0: all)");
  const auto bag_given = [args](const std::string&) { args->bag.given = true; };
  cmd->add_option("--image-topic", args->bag.image_topic,
                  "Bag: the image topic (sensor_msgs/Image or CompressedImage; default: the "
                  "bag's only one)")
      ->each(bag_given);
  cmd->add_option("--camera-info-topic", args->bag.camera_info_topic,
                  "Bag: the camera_info topic (default: camera_info beside the image topic; "
                  "none in the bag, or 'none': the config's)")
      ->each(bag_given);
  cmd->add_option("--base-frame", args->bag.base_frame,
                  "Bag: the robot's tf frame; the camera pose is tf base <- the image's frame_id "
                  "(none in the bag: the config's camera.pose)")
      ->capture_default_str()
      ->each(bag_given);
  cmd->add_option("--odom-frame", args->bag.odom_frame,
                  "Bag: the odometry's tf frame ('none': the robot stands still)")
      ->capture_default_str()
      ->each(bag_given);
  addServeOptions(*cmd, args->serve);
  cmd->callback([args] { runRun(*args); });
}

}  // namespace vsonar::tools
