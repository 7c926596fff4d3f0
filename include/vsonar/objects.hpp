// Object identification along scan lines (SPEC §2.5, the paper's section II
// "Object detection"), and the per-frame result of the vision pipeline.
//
// Per ray and object type: the first continuous set of runs made only of the
// type's `ok` classes in which the `best` class has at least k more pixels than
// all other classes of the set together, and which passes the type's filters
// (ground width, absolute and relative to range; floor right after it; not the
// blurred edge of another class; not another type). A set that fails does not
// hide the next set of the same type.
// Its range is where the ray through the set's closest pixel meets the floor:
// the boundary between the last pixel before the set and its first pixel.
// docs/algorithm.md states every reading of the paper taken here.
#pragma once

#include <array>
#include <bitset>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "vsonar/color_options.hpp"
#include "vsonar/object_options.hpp"
#include "vsonar/result.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar {

// Fields other than `valid` are meaningful only when it is true.
struct Detection {
  bool valid = false;
  // The set starts at the first scanned pixel: the object reaches closer than
  // the view does, so range_m is only an upper bound (REP 117: -inf).
  bool at_near_edge = false;
  double range_m = std::numeric_limits<double>::quiet_NaN();
  double x_m = std::numeric_limits<double>::quiet_NaN();  // robot frame, on the ray
  double y_m = std::numeric_limits<double>::quiet_NaN();
  std::uint16_t u = 0, v = 0;     // image coordinates of the closest pixel
  std::uint32_t first_pixel = 0;  // pixel indices of the set along the ray
  std::uint32_t last_pixel = 0;
};

struct RayResult {
  double angle_rad = 0.0;
  bool in_view = false;
  // The part of the ground ray that was seen (m): from the first scanned pixel
  // to the first occluding object, or the last scanned pixel. NaN when not in view.
  double visible_start_m = std::numeric_limits<double>::quiet_NaN();
  double visible_end_m = std::numeric_limits<double>::quiet_NaN();
};

// What the vision pipeline reports for one frame: one RayResult per ground
// angle and one Detection per (angle, object type). Reused frame after frame.
class VisionFrame {
 public:
  // Sizes the frame (allocates only when the sizes change).
  void reset(int num_rays, int num_types);
  int numRays() const { return static_cast<int>(rays_.size()); }
  int numTypes() const { return num_types_; }
  RayResult& ray(int k) { return rays_[static_cast<std::size_t>(k)]; }
  const RayResult& ray(int k) const { return rays_[static_cast<std::size_t>(k)]; }
  Detection& at(int k, int type) {
    return detections_[static_cast<std::size_t>(k) * num_types_ + type];
  }
  const Detection& at(int k, int type) const {
    return detections_[static_cast<std::size_t>(k) * num_types_ + type];
  }
  // The share of the rays in view that began, at the near edge of the view,
  // with ground the robot may stand on (ObjectOptions::near_ground_classes;
  // not the gap rule's ground just ahead; 0 with the rule off; NaN with no ray
  // in view), whether or not it was taken for ground.
  double nearGroundShare() const { return near_ground_share_; }
  void setNearGroundShare(double share) { near_ground_share_ = share; }

 private:
  std::vector<RayResult> rays_;
  double near_ground_share_ = 0.0;
  std::vector<Detection> detections_;
  int num_types_ = 0;

 public:
  // Per-ray scratch of ObjectIdentifier::identify (kept here so that identify
  // stays const and thread-safe; sized once with the frame).
  std::vector<std::uint32_t>& identifyScratch() { return scratch_; }
  // ... a ray's runs with learned ground colours made floor
  // (ObjectOptions::near_ground_learn), and the learned colour-table boxes.
  std::vector<Run>& learnedRuns() { return learned_runs_; }
  std::bitset<65536>& learnedBoxes() { return learned_boxes_; }  // a bit per table box

 private:
  std::vector<std::uint32_t> scratch_;
  std::vector<Run> learned_runs_;
  std::bitset<65536> learned_boxes_;
};

class ObjectIdentifier {
 public:
  // ObjectOptions::darker_type is on: classification must keep each scan
  // pixel's luminance (classifyScanLines' keep_luma).
  bool needsLuma() const { return shade_type_ >= 0; }
  // ObjectOptions::near_ground_learn is on: classification must keep each
  // scan pixel's colour-table box (classifyScanLines' keep_boxes).
  bool needsBoxes() const { return learns_; }
  static Result<ObjectIdentifier> create(const ColorOptions& colors, const ObjectOptions& objects);

  int numTypes() const { return static_cast<int>(rules_.size()); }
  // Where rules that walk across the scan lines (ObjectRule::min_across_m) may
  // start a walk on these runs: the middle pixel of every set they could test,
  // bridged or not, and how many pixels across the walk may go on either side
  // (each of those pixels classified with scan.smooth_px around it). For a
  // simulator that renders only what the pipeline reads.
  struct WalkStart {
    int ray = 0;
    std::uint32_t pixel = 0;
    int reach_px = 0;
  };
  void walkStarts(const ScanGeometry& geometry, const ScanRuns& runs,
                  std::vector<WalkStart>& out) const;
  const std::string& typeName(int t) const { return names_[static_cast<std::size_t>(t)]; }

  // Identifies objects on every ray of `geometry` from its runs into `out`
  // (sized to the geometry's rays and numTypes()). `pixels` are the frame's
  // classes off the scan lines, for ObjectRule::min_across_m (without them
  // that test is skipped). `near_ground`: false leaves ground the robot stands
  // on to the object rules (ObjectOptions::near_ground_memory_m: the robot has
  // not stood on such ground); out.nearGroundShare() is measured either way.
  void identify(const ScanGeometry& geometry, const ScanRuns& runs, VisionFrame& out,
                const PixelClasses& pixels = PixelClasses{}, bool near_ground = true) const;

 private:
  struct Rule {
    std::array<bool, 256> ok{};
    bool several_ok = false;            // more than one ok class
    std::array<bool, 256> best_only{};  // `best` alone: what walks across go over
    int best = 0;
    int k = 5;
    double min_width_m = 0.0;
    double min_width_rel = 0.0;
    double min_across_m = 0.0;
    double max_floor_after = 1.0;
    int floor_after_px = 0;
    double min_best_to_floor_after = 0.0;
    int bridge_px = 0;
    std::array<bool, 256> bridges{};  // the classes a bridge may go over
    std::array<bool, 256> edge_of{};
    int edge_px = 0;
    int unless = -1;
    bool occludes = true;
    std::vector<int> peek;
    int peek_px = 0;
    double peek_m = -1.0;
  };
  struct Candidate {
    std::uint32_t first_run, last_run;  // inclusive
  };
  // The runs of one ray.
  struct RayRuns {
    const Run* runs;
    std::uint32_t n;
  };
  // bridge_px: how far apart the ok runs of `c` may be (the bridging of the
  // rule that formed it).
  // The frame a ray's runs came from: geometry, the pixel classes beside it.
  struct Frame {
    const ScanGeometry& g;
    const PixelClasses& pixels;
  };
  bool passes(const Rule& rule, Frame f, const ScanRay& ray, RayRuns r, Candidate c,
              int floor_after, int bridge_px) const;
  // ObjectRule::min_across_m at pixel i of the ray.
  static bool wideAcross(const Rule& rule, Frame f, const ScanRay& ray, std::uint32_t i);
  // ObjectOptions::near_ground_m: the index of the floor run that ends ground
  // the robot stands on at the near edge of the ray, or 0 when there is none.
  std::uint32_t nearGroundEnd(const ScanGeometry& g, const ScanRay& ray, const Run* runs,
                              std::uint32_t n) const;
  // ObjectOptions::floor_shade: a floor-class set far darker than the floor
  // before it, which rises, becomes (or comes before) detection `d`.
  // `luma`: the luminance of the ray's pixels (ScanRuns::luma).
  void floorShade(const ScanGeometry& g, const ScanRay& ray, const std::uint8_t* luma,
                  const Run* runs, std::uint32_t n, Detection& d) const;
  struct Shade {
    double min_width_rel = 0.8, max_range_m = 3.0;
    int min_px = 5, ref_px = 8;
    int ratio_q8 = 154;  // darker_ratio in 1/256ths
  };
  Shade shade_;
  int shade_type_ = -1;  // ObjectOptions::darker_type, -1: off

  std::vector<Rule> rules_;
  std::vector<std::string> names_;
  std::array<bool, 256> floor_{};
  // ObjectOptions::near_ground_learn: the pixels of `ray` (its runs `runs`,
  // n of them; their colour-table boxes `pixel_boxes`) whose class is learned
  // and whose box is set in `learned` become floor; the runs, merged again,
  // go to `out` (cleared first).
  void relabelLearned(const ScanGeometry& g, const ScanRay& ray, const Run* runs, std::uint32_t n,
                      const std::uint16_t* pixel_boxes, const std::bitset<65536>& learned,
                      std::vector<Run>& out) const;
  std::array<bool, 256> ground_{};  // ObjectOptions::near_ground_classes
  std::array<bool, 256> learn_{};   // ObjectOptions::near_ground_learn
  bool learns_ = false;
  std::uint8_t floor_id_ = 0;  // the first floor class: what learned pixels become
  double near_ground_m_ = 0.15;
  double near_ground_share_ = 0.5;
  int near_ground_floor_px_ = 3;
  double near_ground_gap_m_ = 0.0;
};

}  // namespace vsonar
