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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "vsonar/model_options.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/result.hpp"

namespace vsonar {

// One remembered point, as the queries hand it out.
struct ModelPoint {
  bool valid = false;
  double x_m = 0.0;
  double y_m = 0.0;
  double last_seen_s = 0.0;
  // How far it has moved in the robot's frame since it was last seen (odometry:
  // the robot's travel and turn as they move this point), counted when
  // model.keep_near_m > 0, up to model.keep_near_moved_m; else 0.
  double moved_m = 0.0;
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

  ModelPoint at(int slice, int type) const;
  // Whether a motion update at `time_s` keeps point `p` of at(): no older than
  // too_old_s, or within keep_near_m with less than keep_near_moved_m moved.
  bool remembers(const ModelPoint& p, double time_s) const;

  // Figure 3: replace the visible part of the model with what the frame saw at
  // `time_s`. Points closer than the ray's visible start are kept (too close to
  // be seen), points within the visible part that were not seen again are
  // dropped, nearer new points replace older ones. Rays out of view change nothing.
  // The frame's rays must be the model's slices.
  Status visionUpdate(const VisionFrame& frame, double time_s);

  // Figure 4: the robot moved; `new_T_old` maps points of the old robot frame
  // into the new one (from odometry). Drops points older than too_old_s at
  // `time_s` (but not those within keep_near_m that have moved less than
  // keep_near_moved_m since they were seen: remembers()), moves the rest,
  // re-bins them keeping the nearest per slice, and fills the slices between
  // two connected neighbours by intersecting the line through them with each
  // slice's bisector (last seen: the older of the two). The "seen clear" marks
  // of scan() turn with the world, whole slices at a time, each taking the
  // older of the two slices it overlaps (they fade as the robot turns; never
  // younger).
  void motionUpdate(const Eigen::Isometry2d& new_T_old, double time_s);
  // The motion update without odometry (the robot is taken to stand still):
  // nothing moves, and every point older than too_old_s goes, near ones too
  // (how far they moved is not known).
  void ageUpdate(double time_s);

  // Forgets everything (after an odometry jump: nothing remembered is where it was).
  void clear();

  // Nearest range per slice over the types with mask bit set (type t: bit t),
  // +inf where none is known.
  void nearestRanges(std::uint32_t type_mask, std::vector<double>& out) const;

  // The REP-117 scan of the types in `type_mask`: finite = nearest object,
  // +inf = nothing known there and the slice was seen clear of every type of the
  // mask in a vision update no older than too_old_s, NaN = no information.
  void scan(std::uint32_t type_mask, double time_s, std::vector<double>& out) const;

  // Bytes the model holds (its points, clear times, scratch and slice tables).
  std::size_t memoryBytes() const;

 private:
  // A point as stored: 12 bytes. Coordinates in float (sub-micrometre at the
  // ranges a camera sees), time in float seconds after epoch_s_ (rebased as time
  // goes on, so the resolution stays below 0.1 ms), x = NaN for "no point".
  struct Stored {
    float x = std::numeric_limits<float>::quiet_NaN();
    float y = 0.0f;
    float t = 0.0f;
    bool valid() const { return x == x; }
  };
  Stored& point(int slice, int type) {
    return points_[static_cast<std::size_t>(type) * num_angles_ + slice];
  }
  const Stored& point(int slice, int type) const {
    return points_[static_cast<std::size_t>(type) * num_angles_ + slice];
  }
  float& clearSeen(int slice, int type) {
    return clear_seen_[static_cast<std::size_t>(type) * num_angles_ + slice];
  }
  float clearSeen(int slice, int type) const {
    return clear_seen_[static_cast<std::size_t>(type) * num_angles_ + slice];
  }
  // Seconds after the epoch as stored; moves the epoch first when needed.
  float relativeTime(double time_s);
  static constexpr std::uint16_t kFullyMoved = 65535;
  double movedMetres(std::uint16_t share) const {
    return share == kFullyMoved ? options_.keep_near_moved_m
                                : share * (options_.keep_near_moved_m / kFullyMoved);
  }
  void motionUpdateType(int type, const Eigen::Isometry2d& new_T_old, float now, bool keep_near);
  void turnClearMarks(double turn_rad);

  ModelOptions options_;
  int num_angles_;
  int num_types_;
  double increment_;
  bool has_epoch_ = false;
  double epoch_s_ = 0.0;
  std::vector<Stored> points_;     // type-major: [type][slice]
  std::vector<Stored> scratch_;    // the motion update's m_new, one type at a time
  // Per point, the share of keep_near_moved_m it has moved since last seen
  // (kFullyMoved: all of it), and its scratch row; empty when keep_near_m is 0.
  std::vector<std::uint16_t> moved_, moved_scratch_;
  std::vector<int> moved_slice_;   // the motion update: slice of each moved point
  std::vector<float> clear_seen_;  // per (type, slice): last seen without it, -inf never
  std::vector<float> clear_scratch_;  // one row of it, while it turns
  double clear_turn_rad_ = 0.0;  // the turn the marks have not followed yet (<= half a slice)
  // Unit vectors of each slice's lower boundary; the upper boundary of slice k
  // is the lower one of k + 1, its centre (bisector) the lower one turned by
  // half an increment (cos, sin).
  std::vector<double> lower_x_, lower_y_;
  double half_cos_, half_sin_;
};

}  // namespace vsonar
