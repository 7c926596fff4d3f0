// Pictures and JSON of the simulator's closed loop (`vsonar sim`, SPEC §4-5).
#pragma once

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

// One video frame (the three pictures side by side, each scaled to `height`).
RgbImage drawVideoFrame(const sim::ClosedLoop& loop, int height = 320);

// metrics.json of one run; summary.json of several ("runs" and "aggregate").
std::string metricsJson(const sim::RunMetrics& m);
std::string summaryJson(const std::vector<sim::RunMetrics>& runs);

}  // namespace vsonar::io
