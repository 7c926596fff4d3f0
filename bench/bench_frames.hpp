// Frames for the benchmarks: the shipped example scene (examples/data) scaled
// to each size, with fresh sensor noise per frame, as YUYV. "Cold" runs take
// each frame from a pool much larger than the last-level cache, as a newly
// arrived camera frame is; "hot" runs reuse one cached frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/image.hpp"

namespace vsonar::bench {

// The example scene as RGB at width x height (bilinear), plus its label mask
// (nearest), both r, g, b per pixel.
struct Scene {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint8_t> labels_rgb;
};
Scene loadScene(int width, int height);

// RGB → YUYV (BT.601 full range, chroma of the pixel pair averaged) with
// Gaussian noise of `noise_sigma` added to every channel; `seed` varies it.
std::vector<std::uint8_t> toYuyv(const Scene& scene, double noise_sigma, unsigned seed);

// A pool of YUYV frames of at least `pool_bytes` in total, each frame distinct.
class FramePool {
 public:
  FramePool(const Scene& scene, std::size_t pool_bytes);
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

inline constexpr std::size_t kColdPoolBytes = std::size_t{256} << 20;  // 256 MiB

}  // namespace vsonar::bench
