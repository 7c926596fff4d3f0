#include "bench_frames.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>

#include "vsonar/angles.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/sim/arena.hpp"
#include "vsonar/sim/render.hpp"
#include "vsonar/training.hpp"

namespace vsonar::bench {

Config benchConfig(int width, int height, double step_deg) {
  Result<io::LoadedConfig> loaded =
      io::loadConfig(std::string(VSONAR_SOURCE_DIR) + "/config/robocup_aibo.yaml", {});
  if (!loaded) throw std::runtime_error(loaded.error());
  Config c = loaded->config;
  c.camera.camera_info = toCameraInfo(pinholeIntrinsics(width, height, 60.0));
  c.camera.pose.xyz = {0.0, 0.0, 0.25};
  c.camera.pose.rpy = {0.0, 20.0 * kDeg, 0.0};
  c.scan.angle_increment_deg = step_deg;
  return c;
}

Eigen::Isometry3d benchPose(double yaw_deg) {
  return poseFromXyzRpy({0.0, 0.0, 0.25}, {0.0, 20.0 * kDeg, yaw_deg * kDeg}).value();
}

LabelledFrame renderFrame(int width, int height, unsigned seed) {
  const Config c = benchConfig(width, height);
  const CameraModel model = CameraModel::create(toIntrinsics(c.camera.camera_info).value()).value();
  const PlacedCamera cam = PlacedCamera::create(model, benchPose()).value();
  sim::ArenaOptions arena;
  arena.robot_x = -1.0;
  arena.robot_y = 0.2;
  arena.clutter_seed = seed;
  arena.obstacles = 4;  // the frames docs/benchmarks.md's tables were measured on
  arena.in_view = true;
  arena.in_view_min_m = 0.5;
  arena.in_view_max_m = 2.2;
  std::vector<std::string> names;
  for (const ColorClass& k : c.colors.classes) names.push_back(k.name);
  LabelledFrame f;
  f.width = width;
  f.height = height;
  std::vector<std::uint8_t> rgb;
  // The plain renderer of issue 5, as the pipeline's documented runs used.
  sim::RenderOptions ro = sim::RenderOptions::plain();
  ro.seed = seed;
  sim::renderRgb(sim::paperArena(arena), cam, ro, rgb, &f.labels, names);
  f.yuyv = sim::rgbToYuyv(rgb, width, height);
  return f;
}

const ColorTable& benchTable() {
  static const ColorTable table = [] {
    const Config c = benchConfig(320, 240);
    ColorExamples ex(static_cast<int>(c.colors.classes.size()));
    for (unsigned seed : {1u, 2u, 3u}) {
      const LabelledFrame f = renderFrame(320, 240, seed);
      (void)ex.addLabelled(f.view(), f.labels.data(), f.width);
    }
    std::vector<ClassTraining> params;
    for (const ColorClass& k : c.colors.classes) params.push_back({k.confidence, k.shades});
    return trainColorTable(ex, params, unknownClassId(c.colors), c.colors.training).value();
  }();
  return table;
}

FramePool::FramePool(const LabelledFrame& base, std::size_t pool_bytes)
    : width_(base.width),
      height_(base.height),
      frame_bytes_(base.yuyv.size()),
      count_(std::max<std::size_t>(1, (pool_bytes + frame_bytes_ - 1) / frame_bytes_)),
      bytes_(count_ * frame_bytes_) {
  // Eight noise variants of the rendered frame, copied around the pool.
  constexpr std::size_t kVariants = 8;
  std::mt19937 rng(7);
  std::vector<std::vector<std::uint8_t>> variants(kVariants, base.yuyv);
  for (std::size_t v = 1; v < kVariants; ++v) {
    for (std::uint8_t& b : variants[v]) {
      const int x = b + static_cast<int>(rng() % 5) - 2;
      b = static_cast<std::uint8_t>(x < 0 ? 0 : (x > 255 ? 255 : x));
    }
  }
  for (std::size_t i = 0; i < count_; ++i) {
    std::memcpy(bytes_.data() + i * frame_bytes_, variants[i % kVariants].data(), frame_bytes_);
  }
}

ImageView FramePool::frame(std::size_t i) const {
  return {bytes_.data() + (i % count_) * frame_bytes_, width_, height_, 2 * width_,
          PixelFormat::kYuyv};
}

namespace {
struct Pools {
  std::unique_ptr<FramePool> cold, hot;
};
Pools& pools(int w, int h) {
  static std::map<std::pair<int, int>, Pools> cache;
  Pools& p = cache[{w, h}];
  if (!p.cold) {
    const LabelledFrame f = renderFrame(w, h, 4);
    p.cold = std::make_unique<FramePool>(f, kColdPoolBytes);
    p.hot = std::make_unique<FramePool>(f, 0);
  }
  return p;
}
}  // namespace

const FramePool& coldPool(int w, int h) { return *pools(w, h).cold; }
const FramePool& hotPool(int w, int h) { return *pools(w, h).hot; }

}  // namespace vsonar::bench
