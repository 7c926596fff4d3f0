// Frames for the benchmarks: the simulator's rendering of the paper's arena
// (sim::paperArena, clutter in view) by the benchmark camera (60 degrees
// horizontal field of view, pitched 20 degrees down at 0.25 m), as YUYV with
// fresh sensor noise per frame. "Cold" runs take each frame from a pool much
// larger than the last-level cache, as a newly arrived camera frame is; "hot"
// runs reuse one cached frame.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/image.hpp"

namespace vsonar::bench {

inline constexpr std::size_t kColdPoolBytes = std::size_t{256} << 20;  // 256 MiB

// config/robocup_aibo.yaml with the benchmark camera at width x height and
// scan.angle_increment_deg = step_deg.
Config benchConfig(int width, int height, double step_deg = 5.0);
Eigen::Isometry3d benchPose(double yaw_deg = 0.0);

// One rendered frame with its per-pixel class labels (ids of benchConfig's classes).
struct LabelledFrame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> yuyv;
  std::vector<std::uint8_t> labels;
  ImageView view() const { return {yuyv.data(), width, height, 2 * width, PixelFormat::kYuyv}; }
};
LabelledFrame renderFrame(int width, int height, unsigned seed);

// The colour table trained on labelled 320x240 frames (shared by all cases).
const ColorTable& benchTable();

class FramePool {
 public:
  FramePool(const LabelledFrame& base, std::size_t pool_bytes);
  ImageView frame(std::size_t i) const;
  std::size_t size() const { return count_; }
  std::size_t frameBytes() const { return frame_bytes_; }

 private:
  int width_;
  int height_;
  std::size_t frame_bytes_;
  std::size_t count_;
  std::vector<std::uint8_t> bytes_;
};

// Pools per size, built on first use and kept for the whole run.
const FramePool& coldPool(int width, int height);
const FramePool& hotPool(int width, int height);

}  // namespace vsonar::bench
