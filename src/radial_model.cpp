#include "vsonar/radial_model.hpp"

#include <algorithm>
#include <cmath>

#include "vsonar/angles.hpp"
#include "vsonar/object_options.hpp"

namespace vsonar {

Status ModelOptions::validate() const {
  if (!(too_old_s > 0.0) || !std::isfinite(too_old_s)) {
    return Error{"model.too_old_s must be a positive number of seconds"};
  }
  if (!(keep_near_m >= 0.0) || !std::isfinite(keep_near_m)) {
    return Error{"model.keep_near_m must be a distance >= 0 (0: off)"};
  }
  if (!(keep_near_moved_m > 0.0) || !std::isfinite(keep_near_moved_m)) {
    return Error{"model.keep_near_moved_m must be a positive distance"};
  }
  if (!(max_gap_m > 0.0)) return Error{"model.max_gap_m must be > 0"};
  if (!(max_odometry_step_m > 0.0)) return Error{"model.max_odometry_step_m must be > 0"};
  if (!(max_odometry_step_rad > 0.0)) return Error{"model.max_odometry_step_rad must be > 0"};
  return okStatus();
}

RadialModel::RadialModel(const ModelOptions& options, int num_angles, int num_types)
    : options_(options),
      num_angles_(num_angles),
      num_types_(num_types),
      increment_(2.0 * kPi / num_angles),
      points_(static_cast<std::size_t>(num_angles) * num_types),
      scratch_(static_cast<std::size_t>(num_angles)),
      moved_slice_(static_cast<std::size_t>(num_angles)),
      clear_seen_(points_.size(), -std::numeric_limits<float>::infinity()),
      clear_scratch_(static_cast<std::size_t>(num_angles)),
      half_cos_(std::cos(0.5 * increment_)),
      half_sin_(std::sin(0.5 * increment_)) {
  if (options_.keep_near_m > 0.0) {
    moved_.assign(points_.size(), 0);
    moved_scratch_.assign(scratch_.size(), 0);
  }
  lower_x_.reserve(static_cast<std::size_t>(num_angles));
  lower_y_.reserve(static_cast<std::size_t>(num_angles));
  for (int k = 0; k < num_angles; ++k) {
    const double lo = k * increment_ - 0.5 * increment_;
    lower_x_.push_back(std::cos(lo));
    lower_y_.push_back(std::sin(lo));
  }
}

void RadialModel::clear() {
  for (Stored& s : points_) s.x = std::numeric_limits<float>::quiet_NaN();
  std::fill(clear_seen_.begin(), clear_seen_.end(), -std::numeric_limits<float>::infinity());
  clear_turn_rad_ = 0.0;
}

ModelPoint RadialModel::at(int slice, int type) const {
  const Stored& s = point(slice, type);
  ModelPoint p;
  p.valid = s.valid();
  if (p.valid) {
    p.x_m = s.x;
    p.y_m = s.y;
    p.last_seen_s = epoch_s_ + s.t;
    if (!moved_.empty())
      p.moved_m = movedMetres(moved_[static_cast<std::size_t>(type) * num_angles_ + slice]);
  }
  return p;
}

bool RadialModel::remembers(const ModelPoint& p, double time_s) const {
  if (!p.valid) return false;
  if (time_s - p.last_seen_s <= options_.too_old_s) return true;
  return !moved_.empty() && p.range() < options_.keep_near_m &&
         p.moved_m < options_.keep_near_moved_m;
}

std::size_t RadialModel::memoryBytes() const {
  return sizeof(*this) + points_.capacity() * sizeof(Stored) +
         scratch_.capacity() * sizeof(Stored) + moved_slice_.capacity() * sizeof(int) +
         (moved_.capacity() + moved_scratch_.capacity()) * sizeof(std::uint16_t) +
         (clear_seen_.capacity() + clear_scratch_.capacity()) * sizeof(float) +
         (lower_x_.capacity() + lower_y_.capacity()) * sizeof(double);
}

float RadialModel::relativeTime(double time_s) {
  // Stored times are float seconds after the epoch. Every point whose age
  // decides anything is younger than too_old_s (one kept by keep_near_m past it
  // goes by its motion), so moving the epoch up to now every ~17 minutes keeps
  // their resolution below 0.1 ms however long the robot runs.
  constexpr double kRebaseAfterS = 1024.0;
  if (!has_epoch_) {
    has_epoch_ = true;
    epoch_s_ = time_s;
  } else if (std::abs(time_s - epoch_s_) > kRebaseAfterS) {
    const float shift = static_cast<float>(time_s - epoch_s_);
    for (Stored& s : points_) s.t -= shift;
    for (float& c : clear_seen_) c -= shift;  // -inf (never) stays -inf
    epoch_s_ = time_s;
  }
  return static_cast<float>(time_s - epoch_s_);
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
    const std::size_t j = static_cast<std::size_t>((k + 1) % num_angles_);
    if (lower_x_[i] * y - lower_y_[i] * x < 0.0) {
      k = (k + num_angles_ - 1) % num_angles_;
    } else if (lower_x_[j] * y - lower_y_[j] * x >= 0.0) {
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

namespace {

inline double squaredRange(float x, float y) {
  const double dx = x, dy = y;
  return dx * dx + dy * dy;
}
inline double rangeOf(float x, float y) { return std::sqrt(squaredRange(x, y)); }

}  // namespace

Status RadialModel::visionUpdate(const VisionFrame& frame, double time_s) {
  if (frame.numRays() != num_angles_ || frame.numTypes() != num_types_) {
    return Error{"vision frame has " + std::to_string(frame.numRays()) + " rays and " +
                 std::to_string(frame.numTypes()) + " types; the model " +
                 std::to_string(num_angles_) + " and " + std::to_string(num_types_)};
  }
  if (!std::isfinite(time_s)) return Error{"vision update: time is not finite"};
  const float now = relativeTime(time_s);
  for (int a = 0; a < num_angles_; ++a) {
    const RayResult& ray = frame.ray(a);
    if (!ray.in_view) continue;  // ¬SeeAngle(v, α)
    const double start = ray.visible_start_m, end = ray.visible_end_m;
    for (int i = 0; i < num_types_; ++i) {
      Stored& m = point(a, i);
      const Detection& v = frame.at(a, i);
      if (!v.valid) clearSeen(a, i) = now;
      const double range = m.valid() ? rangeOf(m.x, m.y) : 0.0;
      if (m.valid() && range < start) continue;  // too close to be seen: keep
      if (m.valid() && range < end)
        m.x = std::numeric_limits<float>::quiet_NaN();  // not seen again
      if (v.valid && (!m.valid() || v.range_m <= range)) {
        m.x = static_cast<float>(v.x_m);
        m.y = static_cast<float>(v.y_m);
        m.t = now;
        if (!moved_.empty()) moved_[static_cast<std::size_t>(i) * num_angles_ + a] = 0;
      }
    }
  }
  return okStatus();
}

void RadialModel::motionUpdate(const Eigen::Isometry2d& new_T_old, double time_s) {
  const float now = relativeTime(time_s);
  for (int i = 0; i < num_types_; ++i) motionUpdateType(i, new_T_old, now, true);
  turnClearMarks(std::atan2(new_T_old.linear()(1, 0), new_T_old.linear()(0, 0)));
}

void RadialModel::ageUpdate(double time_s) {
  const float now = relativeTime(time_s);
  for (int i = 0; i < num_types_; ++i)
    motionUpdateType(i, Eigen::Isometry2d::Identity(), now, false);
}

void RadialModel::turnClearMarks(double turn_rad) {
  // "Seen clear" belongs to a direction, not to a slice of the robot: when the
  // robot turns, the marks turn with the world, whole slices at a time (the
  // rest of the turn is carried over), and each new slice takes the older mark
  // of the two old slices it overlaps. A mark only ever gets older, so +inf
  // never claims a direction that was not seen clear; marks out of view fade
  // as the robot turns (measured in the simulator: a third of the false +inf
  // of marks that only turn, a quarter of marks that stay with the robot).
  if (!std::isfinite(turn_rad)) return;
  clear_turn_rad_ = wrapAngle(clear_turn_rad_ + turn_rad);
  const int shift = static_cast<int>(std::lround(clear_turn_rad_ / increment_));
  if (shift == 0) return;
  clear_turn_rad_ -= shift * increment_;
  const int n = num_angles_;
  const int side = clear_turn_rad_ >= 0.0 ? -1 : 1;  // the other old slice overlapped
  // New slice k comes from old slice k - shift (and its neighbour on `side`),
  // indices wrapped by a compare, not a division, in this loop over every mark.
  const int first = (n - ((shift % n) + n) % n) % n;  // (0 - shift) mod n
  const float* old = clear_scratch_.data();
  for (int i = 0; i < num_types_; ++i) {
    float* row = &clear_seen_[static_cast<std::size_t>(i) * n];
    std::copy(row, row + n, clear_scratch_.begin());
    int from = first;
    for (int k = 0; k < n; ++k) {
      int next = from + side;
      if (next < 0) next += n;
      if (next >= n) next -= n;
      row[k] = std::min(old[from], old[next]);
      if (++from == n) from = 0;
    }
  }
}

void RadialModel::motionUpdateType(int type, const Eigen::Isometry2d& new_T_old, float now,
                                   bool keep_near) {
  Stored* const row = &points_[static_cast<std::size_t>(type) * num_angles_];
  const double too_old = options_.too_old_s;
  // With keep_near_m: each point's share of keep_near_moved_m moved since seen.
  std::uint16_t* const moved =
      moved_.empty() ? nullptr : &moved_[static_cast<std::size_t>(type) * num_angles_];
  const bool keep_old_near = keep_near && moved != nullptr;
  const double near2 = options_.keep_near_m * options_.keep_near_m;
  const double share_per_m = kFullyMoved / options_.keep_near_moved_m;
  // Age out and move every point (m_old). Each moved point is rounded to what
  // is stored before its slice is found, so a stored point always lies inside
  // its slice. A point (nearly) on the robot keeps its slice.
  for (int a = 0; a < num_angles_; ++a) {
    Stored& m = row[a];
    if (!m.valid()) continue;
    if (double{now} - m.t > too_old &&
        !(keep_old_near && squaredRange(m.x, m.y) < near2 && moved[a] < kFullyMoved)) {
      m.x = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    const Eigen::Vector2d old(m.x, m.y);
    const Eigen::Vector2d p = new_T_old * old;
    if (moved != nullptr) {
      // NaN (a transform that is not finite) saturates: such a point has moved.
      const double share = moved[a] + std::round((p - old).norm() * share_per_m);
      moved[a] = share < kFullyMoved ? static_cast<std::uint16_t>(share) : kFullyMoved;
    }
    m.x = static_cast<float>(p.x());
    m.y = static_cast<float>(p.y());
    const double x = m.x, y = m.y;
    moved_slice_[static_cast<std::size_t>(a)] = x * x + y * y < 1e-6 ? a : sliceOfPoint(x, y);
  }
  auto keepNearest = [&](int slice, float x, float y, float t, std::uint16_t share) {
    Stored& s = scratch_[static_cast<std::size_t>(slice)];
    if (!s.valid() || squaredRange(x, y) <= squaredRange(s.x, s.y)) {
      s = Stored{x, y, t};
      if (moved != nullptr) moved_scratch_[static_cast<std::size_t>(slice)] = share;
    }
  };
  for (Stored& s : scratch_) s.x = std::numeric_limits<float>::quiet_NaN();
  for (int a = 0; a < num_angles_; ++a) {
    const Stored& p = row[a];
    if (!p.valid()) continue;
    const int theta = moved_slice_[static_cast<std::size_t>(a)];
    const std::uint16_t p_moved = moved != nullptr ? moved[a] : 0;
    keepNearest(theta, p.x, p.y, p.t, p_moved);
    const int b = (a + 1) % num_angles_;
    const Stored& q = row[b];
    if (!q.valid()) continue;
    const int phi = moved_slice_[static_cast<std::size_t>(b)];
    if (theta == phi) continue;
    const Eigen::Vector2d pp(p.x, p.y), qq(q.x, q.y);
    const Eigen::Vector2d d = qq - pp;
    if (d.norm() > options_.max_gap_m) continue;  // not connected
    // FillInMissing, the short way round from theta to phi.
    int steps = (phi - theta + num_angles_) % num_angles_;
    int dir = 1;
    if (steps > num_angles_ / 2) {
      steps = num_angles_ - steps;
      dir = -1;
    }
    const float last_seen = std::min(p.t, q.t);  // the older of the two, in both
    const std::uint16_t moved_since = moved != nullptr ? std::max(p_moved, moved[b]) : 0;
    for (int s = 1; s < steps; ++s) {
      const int nu = ((theta + dir * s) % num_angles_ + num_angles_) % num_angles_;
      const double lx = lower_x_[static_cast<std::size_t>(nu)];
      const double ly = lower_y_[static_cast<std::size_t>(nu)];
      const Eigen::Vector2d u(lx * half_cos_ - ly * half_sin_, lx * half_sin_ + ly * half_cos_);
      // pp + t d = r u, r > 0:  solve the 2x2 system by Cramer's rule.
      const double den = d.x() * u.y() - d.y() * u.x();
      if (std::abs(den) < 1e-12) continue;
      const double t = (pp.y() * u.x() - pp.x() * u.y()) / den;
      const Eigen::Vector2d x = pp + t * d;
      if (t < -1e-9 || t > 1 + 1e-9 || x.dot(u) <= 0) continue;  // Intersects(line, ν)
      keepNearest(nu, static_cast<float>(x.x()), static_cast<float>(x.y()), last_seen, moved_since);
    }
  }
  std::copy(scratch_.begin(), scratch_.end(), row);
  if (moved != nullptr) std::copy(moved_scratch_.begin(), moved_scratch_.end(), moved);
}

void RadialModel::nearestRanges(std::uint32_t type_mask, std::vector<double>& out) const {
  out.assign(static_cast<std::size_t>(num_angles_), std::numeric_limits<double>::infinity());
  for (int i = 0; i < std::min(num_types_, kMaxObjectTypes); ++i) {  // the mask's bits
    if (!((type_mask >> i) & 1u)) continue;
    for (int a = 0; a < num_angles_; ++a) {
      const Stored& m = point(a, i);
      if (m.valid())
        out[static_cast<std::size_t>(a)] =
            std::min(out[static_cast<std::size_t>(a)], rangeOf(m.x, m.y));
    }
  }
}

void RadialModel::scan(std::uint32_t type_mask, double time_s, std::vector<double>& out) const {
  nearestRanges(type_mask, out);
  for (int a = 0; a < num_angles_; ++a) {
    double& r = out[static_cast<std::size_t>(a)];
    if (std::isfinite(r)) continue;
    bool seen_clear = true;
    for (int i = 0; i < std::min(num_types_, kMaxObjectTypes); ++i) {
      if ((type_mask >> i) & 1u) {
        seen_clear = seen_clear && time_s - (epoch_s_ + clearSeen(a, i)) <= options_.too_old_s;
      }
    }
    r = seen_clear ? std::numeric_limits<double>::infinity()
                   : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace vsonar
