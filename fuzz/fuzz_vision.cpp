// The vision pipeline with a fuzzed camera (size, K, distortion, pose), scan
// options, colour table and frame: a configuration validate() takes never
// reads outside the frame nor overflows (ASan, UBSan with float-cast-overflow),
// and every reported range is a number or +-inf within the scan's range.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fuzz_util.hpp"
#include "vsonar/config.hpp"
#include "vsonar/io/config_io.hpp"
#include "vsonar/vision.hpp"

namespace {

vsonar::Config preset;

double anyDouble(FuzzedDataProvider& p) {
  // Mostly plausible values, sometimes anything (huge, tiny, inf, NaN).
  switch (p.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      return p.ConsumeFloatingPoint<double>();
    case 1:
      return p.ConsumeFloatingPointInRange<double>(-1e6, 1e6);
    default:
      return p.ConsumeFloatingPointInRange<double>(-10.0, 10.0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  preset = vsonar::io::loadConfig(VSONAR_SOURCE_DIR "/config/robocup_aibo.yaml", {})
               .value()
               .config;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider p(data, size);
  vsonar::Config c = preset;
  vsonar::CameraInfo& info = c.camera.camera_info;
  info.image_width = 2 * p.ConsumeIntegralInRange<int>(1, 100);
  info.image_height = 2 * p.ConsumeIntegralInRange<int>(1, 80);
  const double f = p.ConsumeFloatingPointInRange<double>(0.5, 2000.0);
  info.camera_matrix.data = {p.ConsumeBool() ? f : anyDouble(p), anyDouble(p),
                             info.image_width * p.ConsumeFloatingPointInRange<double>(-1.5, 2.5),
                             0.0, p.ConsumeBool() ? f : anyDouble(p),
                             info.image_height * p.ConsumeFloatingPointInRange<double>(-1.5, 2.5),
                             0.0, 0.0, 1.0};
  switch (p.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      info.distortion_model = "none";
      info.distortion_coefficients = {1, 0, {}};
      break;
    case 1:
      info.distortion_model = "plumb_bob";
      info.distortion_coefficients = {1, 5, {}};
      for (int i = 0; i < 5; ++i)
        info.distortion_coefficients.data.push_back(p.ConsumeFloatingPointInRange<double>(-1, 1));
      break;
    default:
      info.distortion_model = "equidistant";
      info.distortion_coefficients = {1, 4, {}};
      for (int i = 0; i < 4; ++i)
        info.distortion_coefficients.data.push_back(p.ConsumeFloatingPointInRange<double>(-1, 1));
      break;
  }
  for (double& x : c.camera.pose.xyz) x = p.ConsumeFloatingPointInRange<double>(-2.0, 2.0);
  for (double& a : c.camera.pose.rpy) a = anyDouble(p);
  const double increments[] = {0.1, 1.0, 5.0, 10.0, 45.0, 90.0};
  c.scan.angle_increment_deg = increments[p.ConsumeIntegralInRange<int>(0, 5)];
  c.scan.max_range_m = p.ConsumeBool() ? anyDouble(p) : 20.0;
  c.scan.smooth_px = p.ConsumeIntegralInRange<int>(0, 3);
  if (!vsonar::validate(c).ok()) return 0;

  vsonar::ColorTable table;
  const std::vector<std::uint8_t> classes = p.ConsumeBytes<std::uint8_t>(256);
  const int n = static_cast<int>(c.colors.classes.size());
  for (int b = 0; b < vsonar::ColorTable::kSize; ++b)
    table.data()[b] = classes.empty() ? 0 : classes[static_cast<std::size_t>(b) % classes.size()] % n;
  vsonar::Result<vsonar::VisionPipeline> pipeline = vsonar::VisionPipeline::create(c, table);
  if (!pipeline) return 0;

  const int w = info.image_width, h = info.image_height;
  std::vector<std::uint8_t> frame = p.ConsumeRemainingBytes<std::uint8_t>();
  frame.resize(static_cast<std::size_t>(w) * h * 3, 128);
  const vsonar::ImageView view{frame.data(), w, h, 3 * w, vsonar::PixelFormat::kYuv444};
  vsonar::VisionFrame out;
  if (!pipeline->process(view, out).ok()) return 0;
  for (int k = 0; k < out.numRays(); ++k) {
    for (int t = 0; t < out.numTypes(); ++t) {
      const vsonar::Detection& d = out.at(k, t);
      if (d.valid)
        vsonar::fuzz::check(d.range_m >= 0.0 && d.range_m <= c.scan.max_range_m * (1 + 1e-9),
                            "a detection lies within the scan's range");
    }
  }
  return 0;
}
