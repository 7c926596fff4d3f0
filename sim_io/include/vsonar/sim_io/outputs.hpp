// Pictures and JSON of the simulator's closed loop (`vsonar sim`, SPEC §4-5).
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "vsonar/io/image_io.hpp"
#include "vsonar/sim/closed_loop.hpp"

namespace vsonar::io {

// The paper's Figure 7: the world from above (floor, floor regions, obstacles in
// their surface colours), the robot's path, an arrow at its end, and a cross
// where it touched something. `pixels_per_m` 150 draws the paper's arena ~650 px wide.
RgbImage drawPath(const sim::ClosedLoop& loop, double pixels_per_m = 150.0);

// A short video of a run (MJPEG in AVI, which OpenCV writes without FFmpeg):
// each frame is the camera's view with scan lines and detections (Figure 1)
// beside the world from above with the path so far (Figure 7) and the radial
// model (Figure 6). Written to a temporary file, renamed by close(): a run
// that fails leaves no half-written video.
class SimVideo {
 public:
  SimVideo();
  ~SimVideo();
  SimVideo(const SimVideo&) = delete;
  SimVideo& operator=(const SimVideo&) = delete;
  // `fps`: the video's frame rate (every 5th of 25 Hz camera frames, played at
  // fps 25, is 5x real time).
  Status open(const std::string& path, double fps);
  Status add(const sim::ClosedLoop& loop);
  Status close();
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int frames_ = 0;
};

// model.png of a run: the radial model (Figure 6) with the last frame's view,
// the REP-117 scan's marks and the command (ModelPictureOptions).
RgbImage drawSimModel(const sim::ClosedLoop& loop, int size_px = 640);

// One video frame (the three pictures side by side, each scaled to `height`).
RgbImage drawVideoFrame(const sim::ClosedLoop& loop, int height = 320);

// vsonar sim --record DIR: what the sonar loop received, in the files vsonar
// run reads, and what it answered, as vsonar run writes it:
//   DIR/frames/000000.yuyv ...  every frame the sonar got (raw YUYV; --size WxH)
//   DIR/camera.avi              the same frames as a plain video (MJPEG, the camera's
//                               rate): what any player opens and vsonar run takes as
//                               it is; lossy, so its replay is close, not the same
//   DIR/poses.jsonl             the camera on the robot at each frame (--poses)
//   DIR/odometry.csv            every odometry sample, in the order given (--odometry)
//   DIR/sonar.jsonl             the loop's answer per frame (vsonar run's JSON lines)
//   DIR/config.yaml, table.tm   the config and the colour table the loop ran with
// so that `vsonar run --config DIR/config.yaml --input DIR/frames --size WxH --fps F
// --poses DIR/poses.jsonl --odometry DIR/odometry.csv` (F: the camera's rate; the
// command is in DIR/replay.sh) replays the run and must
// write the same lines: the test that the front ends share one loop. Frames are
// stamped index / F, so a recording needs every frame (no --deliver-every).
class MjpegFile;

class SonarRecorder : public sim::LoopObserver {
 public:
  // Creates DIR (and DIR/frames); fails if they cannot be made.
  static Result<std::unique_ptr<SonarRecorder>> open(const std::string& dir, const Config& config,
                                                     const ColorTable& table, double fps);
  ~SonarRecorder() override;
  SonarRecorder(const SonarRecorder&) = delete;
  SonarRecorder& operator=(const SonarRecorder&) = delete;

  void onOdometry(double t, double x, double y, double theta) override;
  void onFrame(double t, const ImageView& image, const Eigen::Isometry3d& robot_T_camera,
               const VisualSonar& sonar) override;
  // Flushes and closes the files, then writes replay.sh (so a recording with
  // replay.sh is whole): the first error of any write, or of a frame not at
  // index / fps.
  Status close();
  int frames() const { return frames_; }

 private:
  SonarRecorder() = default;
  void fail(std::string message);
  std::string dir_;
  ObjectOptions objects_;
  double fps_ = 25.0;
  int width_ = 0, height_ = 0;
  std::vector<double> odometry_t_;  // the stamps of odometry.csv's lines
  std::FILE* poses_ = nullptr;
  std::FILE* odometry_ = nullptr;
  std::FILE* sonar_ = nullptr;
  std::unique_ptr<MjpegFile> camera_;
  int frames_ = 0;
  std::vector<double> scan_;
  std::string error_;
};

// metrics.json of one run; summary.json of several ("runs" and "aggregate").
std::string metricsJson(const sim::RunMetrics& m);
std::string summaryJson(const std::vector<sim::RunMetrics>& runs);

}  // namespace vsonar::io
