#include "vsonar/radial_model.hpp"

#include <algorithm>
#include <cmath>

namespace vsonar {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNever = -std::numeric_limits<double>::infinity();

}  // namespace

Status ModelOptions::validate() const {
  if (!(too_old_s > 0.0) || !std::isfinite(too_old_s)) {
    return Error{"model.too_old_s must be a positive number of seconds"};
  }
  if (!(max_gap_m > 0.0)) return Error{"model.max_gap_m must be > 0"};
  return okStatus();
}

RadialModel::RadialModel(const ModelOptions& options, int num_angles, int num_types)
    : options_(options),
      num_angles_(num_angles),
      num_types_(num_types),
      increment_(2.0 * kPi / num_angles),
      points_(static_cast<std::size_t>(num_angles) * num_types),
      scratch_(points_.size()),
      clear_seen_s_(points_.size(), kNever) {
  for (int k = 0; k < num_angles; ++k) {
    const double c = k * increment_, lo = c - 0.5 * increment_, hi = c + 0.5 * increment_;
    centre_x_.push_back(std::cos(c));
    centre_y_.push_back(std::sin(c));
    lower_x_.push_back(std::cos(lo));
    lower_y_.push_back(std::sin(lo));
    upper_x_.push_back(std::cos(hi));
    upper_y_.push_back(std::sin(hi));
  }
}

namespace {

// atan2 to about 1e-3 rad (a rational approximation on the octant); the slice
// it suggests is then checked exactly against the slice's boundaries.
inline double fastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = mn / mx;
  double r = a * (0.97239411 - 0.19194795 * a * a);  // atan on [0, 1]
  if (ay > ax) r = 0.5 * kPi - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

}  // namespace

int RadialModel::sliceOfPoint(double x, double y) const {
  int k = static_cast<int>(std::lround(fastAtan2(y, x) / increment_)) % num_angles_;
  if (k < 0) k += num_angles_;
  // Exact: slice k holds the directions from its lower boundary (inclusive) to
  // its upper one (exclusive); the estimate is off by at most one slice.
  for (int it = 0; it < 2; ++it) {
    const std::size_t i = static_cast<std::size_t>(k);
    if (lower_x_[i] * y - lower_y_[i] * x < 0.0) {
      k = (k + num_angles_ - 1) % num_angles_;
    } else if (upper_x_[i] * y - upper_y_[i] * x >= 0.0) {
      k = (k + 1) % num_angles_;
    } else {
      break;
    }
  }
  return k;
}

int RadialModel::sliceOf(double angle_rad) const {
  int k = static_cast<int>(std::lround(angle_rad / increment_)) % num_angles_;
  if (k < 0) k += num_angles_;
  return k;
}

Status RadialModel::visionUpdate(const VisionFrame& frame, double time_s) {
  if (frame.numRays() != num_angles_ || frame.numTypes() != num_types_) {
    return Error{"vision frame has " + std::to_string(frame.numRays()) + " rays and " +
                 std::to_string(frame.numTypes()) + " types; the model " +
                 std::to_string(num_angles_) + " and " + std::to_string(num_types_)};
  }
  if (!std::isfinite(time_s)) return Error{"vision update: time is not finite"};
  for (int a = 0; a < num_angles_; ++a) {
    const RayResult& ray = frame.ray(a);
    if (!ray.in_view) continue;  // ¬SeeAngle(v, α)
    const double start = ray.visible_start_m, end = ray.visible_end_m;
    for (int i = 0; i < num_types_; ++i) {
      ModelPoint& m = point(points_, a, i);
      const Detection& v = frame.at(a, i);
      if (!v.valid) clear_seen_s_[static_cast<std::size_t>(a) * num_types_ + i] = time_s;
      if (m.valid && m.range() < start) continue;  // too close to be seen: keep
      if (m.valid && start <= m.range() && m.range() < end) m.valid = false;  // not seen again
      if (v.valid && (!m.valid || v.range_m <= m.range())) {
        m.valid = true;
        m.x_m = v.x_m;
        m.y_m = v.y_m;
        m.last_seen_s = time_s;
      }
    }
  }
  return okStatus();
}

void RadialModel::keepNearest(std::vector<ModelPoint>& v, int slice, int type,
                              const ModelPoint& p) {
  ModelPoint& m = point(v, slice, type);
  if (!m.valid || p.range() <= m.range()) m = p;
}

void RadialModel::motionUpdate(const Eigen::Isometry2d& new_T_old, double time_s) {
  for (ModelPoint& m : scratch_) m.valid = false;
  // Age out and move every point (m_old).
  for (ModelPoint& m : points_) {
    m.valid = m.valid && time_s - m.last_seen_s <= options_.too_old_s;
    if (!m.valid) continue;
    const Eigen::Vector2d p = new_T_old * Eigen::Vector2d(m.x_m, m.y_m);
    m.x_m = p.x();
    m.y_m = p.y();
  }
  // Slice of each moved point: a point (nearly) on the robot keeps its slice.
  auto sliceOfMoved = [&](const ModelPoint& p, int old_slice) {
    return p.x_m * p.x_m + p.y_m * p.y_m < 1e-6 ? old_slice : sliceOfPoint(p.x_m, p.y_m);
  };
  for (int i = 0; i < num_types_; ++i) {
    for (int a = 0; a < num_angles_; ++a) {
      const ModelPoint& p = point(points_, a, i);
      if (!p.valid) continue;
      const int theta = sliceOfMoved(p, a);
      keepNearest(scratch_, theta, i, p);
      const int b = (a + 1) % num_angles_;
      const ModelPoint& q = point(points_, b, i);
      if (!q.valid) continue;
      const int phi = sliceOfMoved(q, b);
      if (theta == phi) continue;
      const Eigen::Vector2d pp(p.x_m, p.y_m), qq(q.x_m, q.y_m);
      if ((pp - qq).norm() > options_.max_gap_m) continue;  // not connected
      // FillInMissing, the short way round from theta to phi.
      int steps = (phi - theta + num_angles_) % num_angles_;
      int dir = 1;
      if (steps > num_angles_ / 2) {
        steps = num_angles_ - steps;
        dir = -1;
      }
      const double last_seen = std::min(p.last_seen_s, q.last_seen_s);
      const Eigen::Vector2d d = qq - pp;
      for (int s = 1; s < steps; ++s) {
        const int nu = ((theta + dir * s) % num_angles_ + num_angles_) % num_angles_;
        const Eigen::Vector2d u(centre_x_[static_cast<std::size_t>(nu)],
                                centre_y_[static_cast<std::size_t>(nu)]);
        // pp + t d = r u, r > 0:  solve the 2x2 system by Cramer's rule.
        const double den = d.x() * u.y() - d.y() * u.x();
        if (std::abs(den) < 1e-12) continue;
        const double t = (pp.y() * u.x() - pp.x() * u.y()) / den;
        const Eigen::Vector2d x = pp + t * d;
        if (t < -1e-9 || t > 1 + 1e-9 || x.dot(u) <= 0) continue;  // Intersects(line, ν)
        ModelPoint f;
        f.valid = true;
        f.x_m = x.x();
        f.y_m = x.y();
        f.last_seen_s = last_seen;
        keepNearest(scratch_, nu, i, f);
      }
    }
  }
  points_.swap(scratch_);
}

void RadialModel::nearestRanges(std::uint32_t type_mask, std::vector<double>& out) const {
  out.assign(static_cast<std::size_t>(num_angles_), std::numeric_limits<double>::infinity());
  for (int a = 0; a < num_angles_; ++a) {
    for (int i = 0; i < num_types_; ++i) {
      const ModelPoint& m = at(a, i);
      if (m.valid && ((type_mask >> i) & 1u))
        out[static_cast<std::size_t>(a)] = std::min(out[static_cast<std::size_t>(a)], m.range());
    }
  }
}

void RadialModel::scan(std::uint32_t type_mask, double time_s, std::vector<double>& out) const {
  nearestRanges(type_mask, out);
  for (int a = 0; a < num_angles_; ++a) {
    double& r = out[static_cast<std::size_t>(a)];
    if (std::isfinite(r)) continue;
    bool seen_clear = true;
    for (int i = 0; i < num_types_; ++i) {
      if ((type_mask >> i) & 1u) {
        seen_clear =
            seen_clear && time_s - clear_seen_s_[static_cast<std::size_t>(a) * num_types_ + i] <=
                              options_.too_old_s;
      }
    }
    r = seen_clear ? std::numeric_limits<double>::infinity()
                   : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace vsonar
