#include "bench_frames.hpp"

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "vsonar/io/image_io.hpp"

namespace vsonar::bench {

Scene loadScene(int width, int height) {
  const std::string dir = std::string(VSONAR_SOURCE_DIR) + "/examples/data/";
  const Result<io::RgbImage> rgb = io::readRgbImage(dir + "field_train.png");
  const Result<io::RgbImage> labels = io::readRgbImage(dir + "field_train_labels.png");
  if (!rgb || !labels) throw std::runtime_error("bench: cannot read the example scene");
  Scene s;
  s.width = width;
  s.height = height;
  s.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  s.labels_rgb.resize(s.rgb.size());
  const cv::Mat src(rgb->height, rgb->width, CV_8UC3, const_cast<std::uint8_t*>(rgb->rgb.data()));
  const cv::Mat lab(labels->height, labels->width, CV_8UC3,
                    const_cast<std::uint8_t*>(labels->rgb.data()));
  cv::Mat dst(height, width, CV_8UC3, s.rgb.data());
  cv::Mat dst_labels(height, width, CV_8UC3, s.labels_rgb.data());
  cv::resize(src, dst, dst.size(), 0, 0, cv::INTER_LINEAR);
  cv::resize(lab, dst_labels, dst_labels.size(), 0, 0, cv::INTER_NEAREST);
  return s;
}

std::vector<std::uint8_t> toYuyv(const Scene& scene, double noise_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(scene.width) * scene.height * 2);
  auto jitter = [&](std::uint8_t c) {
    const double v = c + noise(rng);
    return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
  };
  for (std::size_t p = 0; p + 1 < static_cast<std::size_t>(scene.width) * scene.height; p += 2) {
    const std::uint8_t* a = &scene.rgb[3 * p];
    const Yuv y0 = rgbToYuv(jitter(a[0]), jitter(a[1]), jitter(a[2]));
    const Yuv y1 = rgbToYuv(jitter(a[3]), jitter(a[4]), jitter(a[5]));
    out[2 * p] = y0.y;
    out[2 * p + 1] = static_cast<std::uint8_t>((y0.u + y1.u + 1) / 2);
    out[2 * p + 2] = y1.y;
    out[2 * p + 3] = static_cast<std::uint8_t>((y0.v + y1.v + 1) / 2);
  }
  return out;
}

FramePool::FramePool(const Scene& scene, std::size_t pool_bytes)
    : width_(scene.width),
      height_(scene.height),
      frame_bytes_(static_cast<std::size_t>(scene.width) * scene.height * 2),
      count_(std::max<std::size_t>(2, (pool_bytes + frame_bytes_ - 1) / frame_bytes_)),
      bytes_(count_ * frame_bytes_) {
  // A few distinct noisy frames, copied around the pool with a small shift so
  // that no two frames are byte-identical.
  constexpr int kDistinct = 8;
  std::vector<std::vector<std::uint8_t>> base;
  for (int i = 0; i < kDistinct; ++i) base.push_back(toYuyv(scene, 3.0, 100 + i));
  for (std::size_t i = 0; i < count_; ++i) {
    std::uint8_t* dst = bytes_.data() + i * frame_bytes_;
    const std::vector<std::uint8_t>& src = base[i % kDistinct];
    const std::size_t shift = 4 * ((i / kDistinct) % 16);
    std::memcpy(dst, src.data() + shift, frame_bytes_ - shift);
    std::memcpy(dst + frame_bytes_ - shift, src.data(), shift);
  }
}

ImageView FramePool::frame(std::size_t i) const {
  ImageView v;
  v.data = bytes_.data() + (i % count_) * frame_bytes_;
  v.width = width_;
  v.height = height_;
  v.stride_bytes = 2 * width_;
  v.format = PixelFormat::kYuyv;
  return v;
}

}  // namespace vsonar::bench
