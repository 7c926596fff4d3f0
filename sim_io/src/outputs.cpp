#include "vsonar/sim_io/outputs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "vsonar/io/config_io.hpp"
#include "vsonar/io/file_util.hpp"
#include "vsonar/io/run_io.hpp"
#include "vsonar/io/tm_file.hpp"
#include "vsonar/io/vision_io.hpp"

#include "cv_image.hpp"
#include "json_util.hpp"

namespace vsonar::io {

using internal::Json;
using internal::round4;

namespace {

cv::Scalar bgrOf(const Eigen::Vector3d& rgb) { return cv::Scalar(rgb.z(), rgb.y(), rgb.x()); }

}  // namespace

RgbImage drawPath(const sim::ClosedLoop& loop, double ppm) {
  const sim::Scene& scene = loop.world().scene;
  // Bounds: the floor's extent (or the path) plus a margin.
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const Eigen::Vector2d& p : scene.floor_extent) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (const Eigen::Isometry2d& p : loop.path()) {
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  lo -= Eigen::Vector2d(0.3, 0.3);
  hi += Eigen::Vector2d(0.3, 0.3);
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) * ppm));
  const int h = static_cast<int>(std::ceil((hi.y() - lo.y()) * ppm));
  constexpr int kShift = 4;
  constexpr double kSub = 1 << kShift;
  // World x to the right, y up.
  auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - lo.x()) * ppm * kSub)),
                     static_cast<int>(std::lround((hi.y() - p.y()) * ppm * kSub)));
  };
  cv::Mat canvas(h, w, CV_8UC3, bgrOf(scene.outside.rgb));
  auto poly = [&](const std::vector<Eigen::Vector2d>& pts, const cv::Scalar& c) {
    std::vector<cv::Point> q;
    for (const Eigen::Vector2d& p : pts) q.push_back(px(p));
    cv::fillPoly(canvas, std::vector<std::vector<cv::Point>>{q}, c, cv::LINE_AA, kShift);
  };
  if (!scene.floor_extent.empty()) poly(scene.floor_extent, bgrOf(scene.floor.rgb));
  for (const sim::FloorRegion& r : scene.regions) {
    if (r.ring) {
      const cv::Point c = px(r.ring->centre);
      const double mid = 0.5 * (r.ring->inner_m + r.ring->outer_m) * ppm;
      cv::circle(
          canvas, c, static_cast<int>(std::lround(mid * kSub)), bgrOf(r.surface.rgb),
          std::max(1, static_cast<int>(std::lround((r.ring->outer_m - r.ring->inner_m) * ppm))),
          cv::LINE_AA, kShift);
      continue;
    }
    poly(r.polygon, bgrOf(r.surface.rgb));
  }
  auto rotated = [](const Eigen::Vector2d& c, const Eigen::Vector2d& half, double yaw) {
    const double cs = std::cos(yaw), sn = std::sin(yaw);
    std::vector<Eigen::Vector2d> out;
    for (const Eigen::Vector2d& k :
         {Eigen::Vector2d(half.x(), half.y()), Eigen::Vector2d(-half.x(), half.y()),
          Eigen::Vector2d(-half.x(), -half.y()), Eigen::Vector2d(half.x(), -half.y())})
      out.push_back(c + Eigen::Vector2d(cs * k.x() - sn * k.y(), sn * k.x() + cs * k.y()));
    return out;
  };
  for (const sim::Box& b : scene.boxes) {
    const std::vector<Eigen::Vector2d> pts = rotated(b.centre, b.size.head<2>() / 2, b.yaw);
    std::vector<cv::Point> q;
    for (const Eigen::Vector2d& p : pts) q.push_back(px(p));
    if (b.z_min > 0.0) {  // lifted (a table top): its outline, the floor shows through
      cv::polylines(canvas, q, true, bgrOf(b.surface.rgb), 2, cv::LINE_AA, kShift);
      continue;
    }
    poly(pts, bgrOf(b.surface.rgb));
    cv::polylines(canvas, q, true, cv::Scalar(20, 20, 20), 1, cv::LINE_AA, kShift);
  }
  for (const sim::Cylinder& c : scene.cylinders) {
    cv::circle(canvas, px(c.centre), static_cast<int>(c.radius * ppm * kSub), bgrOf(c.surface.rgb),
               cv::FILLED, cv::LINE_AA, kShift);
    cv::circle(canvas, px(c.centre), static_cast<int>(c.radius * ppm * kSub),
               cv::Scalar(20, 20, 20), 1, cv::LINE_AA, kShift);
  }
  for (const sim::Sphere& s : scene.spheres) {
    cv::circle(canvas, px(s.centre.head<2>()), static_cast<int>(s.radius * ppm * kSub),
               bgrOf(s.surface.rgb), cv::FILLED, cv::LINE_AA, kShift);
  }
  // The path, darkening from start to end, the arrow at its end.
  const std::vector<Eigen::Isometry2d>& path = loop.path();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double f = static_cast<double>(i) / path.size();
    const cv::Scalar c(40 + 160 * (1 - f), 40 + 160 * (1 - f), 255);
    cv::line(canvas, px(path[i - 1].translation()), px(path[i].translation()), c, 2, cv::LINE_AA,
             kShift);
  }
  if (!path.empty()) {
    const Eigen::Vector2d e = path.back().translation();
    const double yaw = sim::yawOf(path.back());
    const Eigen::Vector2d d = path.back().linear().col(0), n(-d.y(), d.x());
    const Eigen::Vector2d tip = e + 0.15 * d;
    std::vector<cv::Point> arrow = {px(tip), px(e - 0.05 * d + 0.07 * n),
                                    px(e - 0.05 * d - 0.07 * n)};
    std::vector<cv::Point> body;  // the footprint where the robot is now
    const sim::RobotOptions& robot = loop.options().robot;
    for (const Eigen::Vector2d& k : rotated(e, {robot.length_m / 2, robot.width_m / 2}, yaw))
      body.push_back(px(k));
    cv::polylines(canvas, body, true, cv::Scalar(30, 30, 200), 2, cv::LINE_AA, kShift);
    cv::fillConvexPoly(canvas, arrow, cv::Scalar(30, 30, 200), cv::LINE_AA, kShift);
    const Eigen::Vector2d s = path.front().translation();
    cv::circle(canvas, px(s), static_cast<int>(0.04 * ppm * kSub), cv::Scalar(30, 30, 200), 2,
               cv::LINE_AA, kShift);
  }
  for (const Eigen::Vector2d& c : loop.collisionPoints()) {
    const int r = static_cast<int>(0.06 * ppm * kSub);
    const cv::Point p = px(c);
    cv::line(canvas, p - cv::Point(r, r), p + cv::Point(r, r), cv::Scalar(0, 0, 255), 3,
             cv::LINE_AA, kShift);
    cv::line(canvas, p - cv::Point(r, -r), p + cv::Point(r, -r), cv::Scalar(0, 0, 255), 3,
             cv::LINE_AA, kShift);
  }
  char caption[160];  // drawn for every video frame: not metrics(), which sorts
  std::snprintf(caption, sizeof caption, "%.0f s  %.1f m  coverage %.0f%%  collisions %d",
                loop.time(), loop.distance(), 100 * loop.coverage(), loop.collisions());
  internal::drawLabel(canvas, caption, cv::Point(8, h - 10), 0.5);
  // Bottom right: a scale bar of 1 m (0.5 m on a small picture).
  const double bar_m = w >= 300 ? 1.0 : 0.5;
  const int bar = static_cast<int>(std::lround(bar_m * ppm));
  const int bx = w - bar - 12, by = h - 14;
  for (const auto& [c, t] : {std::pair{cv::Scalar(0, 0, 0), 4}, std::pair{cv::Scalar(255, 255, 255), 2}}) {
    cv::line(canvas, cv::Point(bx, by), cv::Point(bx + bar, by), c, t);
    cv::line(canvas, cv::Point(bx, by - 5), cv::Point(bx, by + 2), c, t);
    cv::line(canvas, cv::Point(bx + bar, by - 5), cv::Point(bx + bar, by + 2), c, t);
  }
  internal::drawLabel(canvas, bar_m == 1.0 ? "1 m" : "0.5 m", cv::Point(bx + bar / 2 - 12, by - 8),
                      0.45);
  // Top right: the path's shade from start to now, and the marks.
  if (!path.empty() && w >= 260) {
    char end_s[32];
    std::snprintf(end_s, sizeof end_s, "%.0f s", loop.time());
    int base = 0;
    const int ew = cv::getTextSize(end_s, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &base).width;
    const int kx1 = w - 12 - ew - 6, kx0 = kx1 - 70, ky = 18;
    internal::drawLabel(canvas, "path 0 s", cv::Point(kx0 - 68, ky), 0.42);
    for (int i = 0; i <= kx1 - kx0; ++i) {
      const double f = static_cast<double>(i) / (kx1 - kx0);
      cv::line(canvas, cv::Point(kx0 + i, ky - 9), cv::Point(kx0 + i, ky - 1),
               cv::Scalar(40 + 160 * (1 - f), 40 + 160 * (1 - f), 255), 1);
    }
    internal::drawLabel(canvas, end_s, cv::Point(kx1 + 6, ky), 0.42);
    const char* marks = "o start   > now   x collision";
    const int mw = cv::getTextSize(marks, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &base).width;
    internal::drawLabel(canvas, marks, cv::Point(w - 12 - mw, ky + 18), 0.42);
  }
  return internal::rgbFromBgr(canvas);
}

RgbImage drawSimModel(const sim::ClosedLoop& loop, int size_px) {
  const Config& config = loop.config();
  std::vector<double> scan;
  loop.sonar().scan(loop.sonar().avoidMask(), scan);
  const WanderCommand command = loop.sonar().command(loop.time());
  ModelPictureOptions o;
  o.size_px = size_px;
  o.scan = &scan;
  o.command = &command;
  o.robot_length_m = loop.options().robot.length_m;
  o.robot_width_m = loop.options().robot.width_m;
  return drawModel(loop.model(), config.objects, loop.time(), config.model.too_old_s,
                   loop.hasFrame() ? &loop.lastVision() : nullptr, o);
}

RgbImage drawVideoFrame(const sim::ClosedLoop& loop, int height) {
  const Config& config = loop.config();
  std::vector<cv::Mat> panels;
  // Each panel drawn near the video's height, so that its legends and keys are
  // read at their own size, not shrunk with the picture.
  if (loop.hasFrame()) {
    const CameraModel& cam = loop.pipeline().camera();
    const RgbImage frame{cam.width(), cam.height(), loop.lastRgb()};
    const int scale = std::max(1, static_cast<int>(std::lround(double(height) / cam.height())));
    panels.push_back(internal::bgrFromRgb(
        drawOverlay(frame, loop.pipeline().geometry(), loop.lastVision(), config.objects, scale)));
  }
  panels.push_back(internal::bgrFromRgb(drawPath(loop, 100.0)));
  panels.push_back(internal::bgrFromRgb(drawSimModel(loop, height)));
  std::vector<cv::Mat> scaled;
  for (const cv::Mat& p : panels) {
    cv::Mat s;
    const int w = std::max(2, static_cast<int>(std::lround(p.cols * double(height) / p.rows)) & ~1);
    cv::resize(p, s, cv::Size(w, height), 0, 0, cv::INTER_LINEAR);
    scaled.push_back(s);
  }
  cv::Mat out;
  cv::hconcat(scaled, out);
  return internal::rgbFromBgr(out);
}

// An MJPEG AVI written to PATH.part.avi and renamed by close(): a run that
// fails leaves no half-written video. FFmpeg's MJPEG where OpenCV has it (half
// the size of OpenCV's own encoder, measured), else OpenCV's own.
class MjpegFile {
 public:
  MjpegFile() = default;
  MjpegFile(const MjpegFile&) = delete;
  MjpegFile& operator=(const MjpegFile&) = delete;
  ~MjpegFile() {
    if (writer_.isOpened()) {
      writer_.release();
      std::error_code ec;
      std::filesystem::remove(temp_, ec);  // never closed: not a whole video
    }
  }
  void open(const std::string& path, double fps) {
    path_ = path;
    temp_ = path + ".part.avi";  // keep the extension: OpenCV picks the container by it
    fps_ = fps;
  }
  // The first frame fixes the size; later ones of another size are scaled to it.
  Status add(const cv::Mat& bgr) {
    if (!writer_.isOpened()) {
      size_ = bgr.size();
      const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
      if (!writer_.open(temp_, cv::CAP_FFMPEG, fourcc, fps_, size_) &&
          !writer_.open(temp_, cv::CAP_OPENCV_MJPEG, fourcc, fps_, size_)) {
        return Error{path_ + ": cannot write the video"};
      }
    }
    if (bgr.size() != size_) {
      cv::Mat resized;
      cv::resize(bgr, resized, size_);
      writer_.write(resized);
    } else {
      writer_.write(bgr);
    }
    return okStatus();
  }
  Status close() {
    if (!writer_.isOpened()) return Error{path_ + ": no video frames were written"};
    writer_.release();
    std::error_code ec;
    std::filesystem::rename(temp_, path_, ec);
    if (ec) return Error{path_ + ": cannot write the video: " + ec.message()};
    return okStatus();
  }

 private:
  cv::VideoWriter writer_;
  std::string path_, temp_;
  double fps_ = 25;
  cv::Size size_;
};

struct SimVideo::Impl {
  MjpegFile file;
};

SimVideo::SimVideo() : impl_(std::make_unique<Impl>()) {}

SimVideo::~SimVideo() = default;

Status SimVideo::open(const std::string& path, double fps) {
  impl_->file.open(path, fps);
  frames_ = 0;
  return okStatus();
}

Status SimVideo::add(const sim::ClosedLoop& loop) {
  if (Status s = impl_->file.add(internal::bgrFromRgb(drawVideoFrame(loop))); !s) return s;
  ++frames_;
  return okStatus();
}

Status SimVideo::close() { return impl_->file.close(); }

namespace {

Json metricsObject(const sim::RunMetrics& m) {
  Json j;
  j["seed"] = m.seed;
  j["seconds"] = round4(m.seconds);
  j["collisions"] = m.collisions;
  j["collisions_moving"] = m.collisions_moving;
  j["collisions_moving_unseen"] = m.collisions_moving_unseen;
  j["time_to_first_collision_s"] =
      m.time_to_first_collision_s < 0 ? Json(nullptr) : Json(round4(m.time_to_first_collision_s));
  j["coverage"] = round4(m.coverage);
  j["distance_m"] = round4(m.distance_m);
  j["mean_speed_mps"] = round4(m.mean_speed_mps);
  j["min_clearance_m"] = round4(m.min_clearance_m);
  j["range_error_median_m"] = round4(m.range_error_median_m);
  j["range_error_p95_m"] = round4(m.range_error_p95_m);
  j["range_samples"] = m.range_samples;
  j["frames"] = m.frames;
  j["frames_dropped"] = m.frames_dropped;
  j["warnings"] = m.warnings;
  j["vision_us_per_frame"] = round4(m.vision_us_per_frame);
  j["model_us_per_frame"] = round4(m.model_us_per_frame);
  j["final_odometry_error_m"] = round4(m.final_odometry_error_m);
  return j;
}

}  // namespace

std::string metricsJson(const sim::RunMetrics& m) { return metricsObject(m).dump(2) + "\n"; }

std::string summaryJson(const std::vector<sim::RunMetrics>& runs) {
  Json root;
  Json list = Json::array();
  int collisions = 0, with_collision = 0, moving = 0, unseen = 0, with_seen = 0;
  double coverage = 0.0;
  std::vector<double> medians;
  for (const sim::RunMetrics& m : runs) {
    list.push_back(metricsObject(m));
    collisions += m.collisions;
    with_collision += m.collisions > 0;
    moving += m.collisions_moving;
    unseen += m.collisions_moving_unseen;
    with_seen += m.collisions - m.collisions_moving_unseen > 0;
    coverage += m.coverage;
    if (m.range_samples > 0) medians.push_back(m.range_error_median_m);
  }
  std::sort(medians.begin(), medians.end());
  root["runs"] = list;
  Json a;
  a["runs"] = runs.size();
  a["collisions_total"] = collisions;
  a["runs_with_collision"] = with_collision;
  // Contacts with walking robots; those never in view within too_old_s before
  // contact (from behind or the side) no camera-only robot could avoid.
  a["collisions_moving"] = moving;
  a["collisions_moving_unseen"] = unseen;
  a["runs_with_avoidable_collision"] = with_seen;
  a["coverage_mean"] = runs.empty() ? 0.0 : round4(coverage / runs.size());
  a["range_error_median_m"] = medians.empty() ? 0.0 : round4(medians[medians.size() / 2]);
  root["aggregate"] = a;
  return root.dump(2) + "\n";
}

// ---- vsonar sim --record ----------------------------------------------------------

Result<std::unique_ptr<SonarRecorder>> SonarRecorder::open(const std::string& dir,
                                                           const Config& config,
                                                           const ColorTable& table, double fps) {
  if (!(fps > 0.0)) return Error{"record: the frame rate must be > 0"};
  std::error_code ec;
  std::filesystem::create_directories(dir + "/frames", ec);
  if (ec) return Error{dir + "/frames: cannot create the folder: " + ec.message()};
  std::filesystem::remove(dir + "/camera.avi", ec);  // written whole by close()
  TmFile tm;
  tm.table = table;
  if (Status s = writeTmFile(dir + "/table.tm", tm); !s) return Error{s.error()};
  Config replay = config;
  replay.colors.table = "table.tm";  // beside the config
  replay.colors.col.clear();         // the classes are in the config
  if (Status s = writeFileAtomic(dir + "/config.yaml", toYaml(replay)); !s) return Error{s.error()};
  std::unique_ptr<SonarRecorder> r(new SonarRecorder());
  r->dir_ = dir;
  r->camera_ = std::make_unique<MjpegFile>();
  r->camera_->open(dir + "/camera.avi", fps);
  r->objects_ = config.objects;
  r->fps_ = fps;
  r->width_ = config.camera.camera_info.image_width;
  r->height_ = config.camera.camera_info.image_height;
  std::filesystem::remove(dir + "/replay.sh", ec);  // written by close(): the recording is whole
  for (auto [file, name] :
       {std::pair{&r->poses_, "poses.jsonl"}, std::pair{&r->odometry_, "odometry.csv"},
        std::pair{&r->sonar_, "sonar.jsonl"}}) {
    const std::string path = dir + "/" + name;
    *file = std::fopen(path.c_str(), "w");
    if (!*file) return Error{path + ": cannot open for writing"};
  }
  std::fputs("t,x,y,theta\n", r->odometry_);
  return r;
}

SonarRecorder::~SonarRecorder() {
  for (std::FILE* f : {poses_, odometry_, sonar_})
    if (f) std::fclose(f);
}

void SonarRecorder::fail(std::string message) {
  if (error_.empty()) error_ = std::move(message);
}

void SonarRecorder::onOdometry(double t, double x, double y, double theta) {
  if (!error_.empty()) return;
  odometry_t_.push_back(t);
  if (std::fprintf(odometry_, "%.17g,%.17g,%.17g,%.17g\n", t, x, y, theta) < 0)
    fail(dir_ + "/odometry.csv: write failed");
}

void SonarRecorder::onFrame(double t, const ImageView& image,
                            const Eigen::Isometry3d& robot_T_camera, const VisualSonar& sonar) {
  if (!error_.empty()) return;
  // vsonar run stamps a folder's frames index / fps: the same double only if
  // every frame is here.
  if (t != frames_ / fps_) {
    fail("record: the frame at " + std::to_string(t) + " s is not frame " +
         std::to_string(frames_) + " at " + std::to_string(fps_) +
         " fps (a recording needs every frame: no --deliver-every)");
    return;
  }
  char name[32];
  std::snprintf(name, sizeof name, "%06d.yuyv", frames_);
  const std::string path = dir_ + "/frames/" + name;
  std::string bytes;
  const std::size_t row = static_cast<std::size_t>(2 * image.width);
  bytes.reserve(row * static_cast<std::size_t>(image.height));
  for (int v = 0; v < image.height; ++v) {
    const std::uint8_t* p = image.data + static_cast<std::ptrdiff_t>(v) * image.stride_bytes;
    bytes.append(reinterpret_cast<const char*>(p), row);
  }
  // Plain writes (one sync would be per frame with writeFileAtomic): a
  // recording is whole only once close() wrote replay.sh.
  std::FILE* f = std::fopen(path.c_str(), "wb");
  const bool written = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  if (!f || std::fclose(f) != 0 || !written) {
    fail(path + ": write failed");
    return;
  }
  // The plain video: each pixel back to RGB by vsonar's own full-range inverse
  // (OpenCV's YUYV conversion is the limited-range one), which vsonar run's
  // reading of the video undoes.
  if (Status s = camera_->add(internal::bgrFromRgb(toRgb(image))); !s) {
    fail(s.error());
    return;
  }
  std::array<double, 3> xyz{}, rpy{};
  xyzRpyOfPose(robot_T_camera, xyz, rpy);
  if (std::fprintf(poses_,
                   "{\"t\": %.17g, \"xyz\": [%.17g, %.17g, %.17g], "
                   "\"rpy\": [%.17g, %.17g, %.17g]}\n",
                   t, xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]) < 0) {
    fail(dir_ + "/poses.jsonl: write failed");
    return;
  }
  RunRecord record = frameRecord(sonar, frames_, t, name, scan_);
  // The warnings as vsonar run says them: an odometry sample's by its line in
  // odometry.csv (the header is line 1).
  for (SonarWarning w : sonar.warnings()) {
    if (w.kind == SonarWarning::Kind::kOdometry) {
      const auto at = std::find(odometry_t_.begin(), odometry_t_.end(), w.t);
      if (at != odometry_t_.end()) w.id = static_cast<long>(at - odometry_t_.begin()) + 2;
    }
    record.warnings.push_back(sonarWarningText(w, name, "odometry.csv"));
  }
  const std::string line = runJsonLine(record, objects_) + "\n";
  if (std::fwrite(line.data(), 1, line.size(), sonar_) != line.size()) {
    fail(dir_ + "/sonar.jsonl: write failed");
    return;
  }
  ++frames_;
}

Status SonarRecorder::close() {
  for (auto [file, name] :
       {std::pair{&poses_, "poses.jsonl"}, std::pair{&odometry_, "odometry.csv"},
        std::pair{&sonar_, "sonar.jsonl"}}) {
    if (*file && std::fclose(*file) != 0) fail(dir_ + "/" + name + ": write failed");
    *file = nullptr;
  }
  if (!error_.empty()) return Error{error_};
  if (frames_ > 0)
    if (Status s = camera_->close(); !s) return s;
  // Last: the command that replays it, the mark of a whole recording.
  char command[512];
  std::snprintf(command, sizeof command,
                "#!/bin/sh\n# Replays the recorded run through vsonar run: run.jsonl must equal "
                "sonar.jsonl.\ncd \"$(dirname \"$0\")\" && exec vsonar run --config config.yaml "
                "--input frames --size %dx%d --fps %.17g --poses poses.jsonl --odometry "
                "odometry.csv -o run.jsonl \"$@\"\n",
                width_, height_, fps_);
  const std::string script = dir_ + "/replay.sh";
  if (Status s = writeFileAtomic(script, command); !s) return Error{s.error()};
  std::error_code ec;
  std::filesystem::permissions(script, std::filesystem::perms::owner_exec,
                               std::filesystem::perm_options::add, ec);
  if (ec) return Error{script + ": cannot make it executable: " + ec.message()};
  return okStatus();
}

}  // namespace vsonar::io
