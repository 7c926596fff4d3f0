// The radial model (SPEC §2.6, the paper's section III, Figures 3-5): per object
// type and per angle slice, the closest point seen recently (x, y in the robot
// frame) and when it was last seen. It remembers what the camera no longer
// sees, moves with the robot's odometry, and keeps objects connected as the
// robot approaches them. Time comes from the caller's stamps, never a clock.
//
//   slice k covers ground angles [θ_k - inc/2, θ_k + inc/2), θ_k = k · inc (the scan's rays)
//
// docs/algorithm.md states what the paper leaves open and what was decided.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "vsonar/model_options.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/result.hpp"

namespace vsonar {

struct ModelPoint {
  bool valid = false;
  double x_m = 0.0;
  double y_m = 0.0;
  double last_seen_s = 0.0;
  double range() const { return std::hypot(x_m, y_m); }
};

class RadialModel {
 public:
  // `num_angles` slices (the scan's rays) for `num_types` object types.
  RadialModel(const ModelOptions& options, int num_angles, int num_types);

  int numAngles() const { return num_angles_; }
  int numTypes() const { return num_types_; }
  double angleIncrementRad() const { return increment_; }
  // Slice of a ground angle (rad), in 0 .. numAngles() - 1.
  int sliceOf(double angle_rad) const;
  // Slice of the direction of point (x, y) ≠ 0, exactly (no atan2 per point).
  int sliceOfPoint(double x, double y) const;

  const ModelPoint& at(int slice, int type) const {
    return points_[static_cast<std::size_t>(slice) * num_types_ + type];
  }

  // Figure 3: replace the visible part of the model with what the frame saw at
  // `time_s`. Points closer than the ray's visible start are kept (too close to
  // be seen), points within the visible part that were not seen again are
  // dropped, nearer new points replace older ones. Rays out of view change nothing.
  // The frame's rays must be the model's slices.
  Status visionUpdate(const VisionFrame& frame, double time_s);

  // Figure 4: the robot moved; `new_T_old` maps points of the old robot frame
  // into the new one (from odometry). Drops points older than too_old_s at
  // `time_s`, moves the rest, re-bins them keeping the nearest per slice, and
  // fills the slices between two connected neighbours by intersecting the line
  // through them with each slice's bisector (last seen: the older of the two).
  void motionUpdate(const Eigen::Isometry2d& new_T_old, double time_s);

  // Nearest range per slice over the types with mask bit set (type t: bit t),
  // +inf where none is known.
  void nearestRanges(std::uint32_t type_mask, std::vector<double>& out) const;

  // The REP-117 scan of the types in `type_mask`: finite = nearest object,
  // +inf = nothing known there and the slice was seen clear of every type of the
  // mask in a vision update no older than too_old_s, NaN = no information.
  void scan(std::uint32_t type_mask, double time_s, std::vector<double>& out) const;

 private:
  ModelPoint& point(std::vector<ModelPoint>& v, int slice, int type) {
    return v[static_cast<std::size_t>(slice) * num_types_ + type];
  }
  void keepNearest(std::vector<ModelPoint>& v, int slice, int type, const ModelPoint& p);

  ModelOptions options_;
  int num_angles_;
  int num_types_;
  double increment_;
  std::vector<ModelPoint> points_;
  std::vector<ModelPoint> scratch_;  // the motion update's m_new
  // Unit vectors of each slice's centre (bisector) and boundaries.
  std::vector<double> centre_x_, centre_y_, lower_x_, lower_y_, upper_x_, upper_y_;
  std::vector<double> clear_seen_s_;  // per (slice, type): last time seen without it, -inf never
};

}  // namespace vsonar
