// The radial model with fuzzed detections and motions (any finite or
// non-finite numbers a caller may pass): no UB, and every scan range is a
// number >= 0, +inf or NaN (REP 117).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "fuzz_util.hpp"
#include "vsonar/radial_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider p(data, size);
  vsonar::ModelOptions o;
  o.too_old_s = p.ConsumeFloatingPointInRange<double>(0.01, 100.0);
  o.max_gap_m = p.ConsumeFloatingPointInRange<double>(0.001, 10.0);
  o.keep_near_m = p.ConsumeBool() ? p.ConsumeFloatingPointInRange<double>(0.0, 2.0) : 0.0;
  o.keep_near_moved_m = p.ConsumeFloatingPointInRange<double>(0.001, 5.0);
  const int angles = p.PickValueInArray({4, 8, 72, 360});
  const int types = p.ConsumeIntegralInRange<int>(1, 32);
  vsonar::RadialModel model(o, angles, types);
  vsonar::VisionFrame frame;
  std::vector<double> ranges;
  double t = 0.0;
  while (p.remaining_bytes() > 0) {
    t += p.ConsumeFloatingPointInRange<double>(-0.1, 1.0);  // stamps may even go back
    if (p.ConsumeBool()) {
      frame.reset(angles, types);
      for (int k = 0; k < angles; ++k) {
        vsonar::RayResult& r = frame.ray(k);
        r.angle_rad = 2.0 * M_PI * k / angles;
        r.in_view = p.ConsumeBool();
        r.visible_start_m = p.ConsumeFloatingPoint<double>();
        r.visible_end_m = p.ConsumeFloatingPoint<double>();
        for (int ty = 0; ty < types; ++ty) {
          vsonar::Detection& d = frame.at(k, ty);
          d = vsonar::Detection{};
          d.valid = p.ConsumeBool();
          d.range_m = p.ConsumeFloatingPoint<double>();
          d.x_m = d.range_m * std::cos(r.angle_rad);
          d.y_m = d.range_m * std::sin(r.angle_rad);
          d.at_near_edge = p.ConsumeBool();
        }
      }
      (void)model.visionUpdate(frame, t);
    } else {
      const Eigen::Isometry2d m = Eigen::Translation2d(p.ConsumeFloatingPoint<double>(),
                                                       p.ConsumeFloatingPoint<double>()) *
                                  Eigen::Rotation2Dd(p.ConsumeFloatingPoint<double>());
      if (p.ConsumeBool()) {
        model.motionUpdate(m, t);
      } else {
        model.ageUpdate(t);
      }
    }
    for (int k = 0; k < angles; ++k) {  // remembers() on every point, whatever it holds
      const vsonar::ModelPoint q = model.at(k, 0);
      (void)model.remembers(q, t);
      vsonar::fuzz::check(!q.valid || (q.moved_m >= 0.0 && q.moved_m <= o.keep_near_moved_m),
                          "a point has moved between 0 and keep_near_moved_m");
    }
    model.scan(p.ConsumeIntegral<std::uint32_t>(), t, ranges);
    for (double r : ranges)
      vsonar::fuzz::check(std::isnan(r) || r >= 0.0, "a scan range is >= 0, +inf or NaN");
  }
  return 0;
}
