// The objects section of the config (SPEC §2.5, §3): floor classes and the
// per-type rules of object identification. Defaults live here (config.hpp
// gathers the sections).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vsonar {

// Identification rule of one object type (SPEC §2.5, the paper's section II
// "Object detection"): the first continuous run of pixels made only of `ok`
// classes with at least `k` more pixels of `best` than of the other classes.
// Extra filters decide between types made of the same colours (the paper's
// wall / stripe test); `peek_types` re-labels an obstacle when one of those
// types starts within `peek_px` pixels (and `peek_m` of ground) after its end
// (the robot peek-ahead).
struct ObjectRule {
  std::string name;
  std::vector<std::string> ok;
  std::string best;
  int k = 5;
  // Ground width (m along the ray, as if the set lay flat) the run set must
  // cover at least: with a small k, the minimum size in metres, so that a far
  // object of few pixels counts and speckle near the robot does not.
  double min_width_m = 0.0;
  // The same, relative to the set's range (0: off). Upright things rise in the
  // image: a surface of height H at range d, seen from a camera at height h,
  // covers at least d·H/(h−H) of ground as if flat; a flat line only its width.
  double min_width_rel = 0.0;
  // Ground width (m) the set must also cover *across* the ray (0: off): from
  // the set's middle pixel (and, of a set of several ok classes, from the
  // middle of its lead: algorithm.md §5), the image is walked across the scan
  // line both ways over pixels of the `best` class (gaps of up to 2 other
  // pixels), and the two
  // ends are placed on the floor. A field line is thin on the ground in some
  // direction: seen end-on it is long along the ray but only its width across
  // it. An upright wall is wide across (and its pixels above the horizon, or
  // reaching the image's side, count as wide). Needs the frame's pixels.
  double min_across_m = 0.0;
  // The set is flat, not of this type, when more than this share of the pixels
  // right after it (as many as the set has, at least k) is floor: beyond a line
  // lies floor, above a wall stands whatever is behind it (1: off).
  double max_floor_after = 1.0;
  // The window of max_floor_after holds at most this many pixels (0: as many
  // as the set has). A large flat set (a mat) followed by a strip of floor and
  // then a wall has floor right after it, but little of it in a window as
  // long as itself.
  int floor_after_px = 0;
  // `best` pixels of the set must be >= this times the floor pixels after it to
  // the end of the scan line (0: off; the rule before max_floor_after).
  double min_best_to_floor_after = 0.0;
  // A run of other classes of at most this many pixels between two runs of the
  // set is bridged: it joins the set, its pixels counted against `best` (sensor
  // noise inside an object; 0: the paper's sets, which any other pixel ends).
  int bridge_px = 0;
  // The classes a bridge may go over (empty: any). A run of floor between two
  // runs of an object is floor seen between two things; a line's white between
  // mixed pixels is a line: neither is noise inside one object.
  std::vector<std::string> bridge_over;
  // A set of at most `edge_px` pixels touching a run of one of `edge_of`
  // classes is that run's blurred edge (mixed pixels), not of this type.
  std::vector<std::string> edge_of;
  int edge_px = 0;
  // A set that would be of this other type is not of this type (stripe: unless wall).
  std::string unless;
  // Whether the type hides what is behind it (ends the ray's visible part).
  bool occludes = true;
  std::vector<std::string> peek_types;
  int peek_px = 0;
  // Peek-ahead also needs the two sets close on the ground: the floor between
  // the end of this set and the start of the other is at most this (m; < 0: off).
  double peek_m = -1.0;
  // Colour of the type in overlays and pictures.
  std::array<std::uint8_t, 3> display_rgb{255, 0, 255};
};

// At most this many object types: sets of types (behavior.avoid_types, the
// model's queries) are 32-bit masks.
inline constexpr int kMaxObjectTypes = 32;
// The longest reference of ObjectOptions::darker_ref_px (floor pixels kept per ray).
inline constexpr int kMaxDarkerRefPx = 16;

struct ObjectOptions {
  // Classes that are free floor. A floor may have several colours.
  std::vector<std::string> floor_classes;
  // Classes that neither block nor are floor (tape, field lines, ...).
  std::vector<std::string> ignore_classes;
  std::vector<ObjectRule> types;
  // What the robot stands on ([]: off). A stretch of these classes (and runs
  // of others of at most 2 pixels: noise) at the near edge of the view, at
  // least `near_ground_m` long on the ground and ended by a run of at least
  // `near_ground_floor_px` floor pixels, is ground of a colour the table does
  // not call floor (a mat, a rug the robot is on or at): not an obstacle, and
  // the ray's view starts where the floor does, so the model keeps what it
  // remembers of that stretch. Only classes a mat can read as (not a ball's
  // or a robot's). One frame cannot tell such ground from an object of these
  // classes wider than the view right in front of the robot and low enough to
  // show floor beyond it; the model's memory of that object, seen while the
  // robot came closer, is what stays (algorithm.md §5).
  std::vector<std::string> near_ground_classes;
  double near_ground_m = 0.1;
  int near_ground_floor_px = 3;
  // ... and only when at least this share of the rays in view shows it.
  double near_ground_share = 0.5;
  // The stretch may also begin after a strip of floor of at most this length
  // (m of ground) at the near edge of the view: a mat the robot is about to
  // step on, which the same argument covers — what it remembers of the strip
  // and the stretch stays (0: the stretch must begin at the near edge).
  double near_ground_gap_m = 0.0;
  // In a sequence (the sonar loop of vsonar run, vsonar sim, the ROS node),
  // ground the robot stands on is what it has stood on: the rule holds in a
  // frame only while the share of rays that showed such ground at the near
  // edge, an exponential average over the robot's travel (by odometry) with a
  // scale of `near_ground_memory_m` (1 at the start and after an odometry
  // jump: a robot may be put down on a mat), is at least `near_ground_share`. What the robot stands
  // on changes only when it moves: turning on the carpet towards a low box that fills the view does
  // not make the box ground (0: off, each frame on its own, as vsonar eval's).
  double near_ground_memory_m = 0.0;
  // Colours of the ground the robot stands on are floor in the rest of the
  // frame ([]: off). While the rule above holds in a frame, the colour-table
  // boxes of the pixels of these classes (a subset of near_ground_classes) on
  // the stretches it took for ground are learned; beyond the stretches, and
  // on every other ray, a pixel of these classes whose box was learned is
  // floor. A rug the table calls unknown is then floor also where one ray
  // alone cannot tell (a wall right after it, a box standing on it), and what
  // stands on it, of other colours, is found. Needs each scan pixel's box,
  // which the vision pipeline keeps when this is on (not runs from a
  // segmented image); learned afresh in each frame.
  std::vector<std::string> near_ground_learn;
  // Obstacles of the floor's colour but darker (issue 13; "": off). On each
  // ray, before `darker_type`'s own detection, a set of floor-class pixels
  // (other classes of at most 2 pixels inside it: noise) whose luminance is
  // below `darker_ratio` times the mean of the `darker_ref_px` floor pixels of
  // the floor's own shade before it (pixels of `darker_type`'s own classes
  // join the set whatever their shade: a dark box the table calls partly
  // floor, partly unknown), of at least `darker_min_px` pixels, and
  // which rises — its ground width as if flat at least `darker_min_width_rel`
  // times its range, which a flat shadow or a darker patch of carpet is not —
  // is a detection of `darker_type`, when it begins within `darker_max_range_m`
  // (further, a pixel row covers so much floor that light falling off reads as
  // an edge; algorithm.md §5).
  std::string darker_type;
  double darker_ratio = 0.6;
  int darker_min_px = 5;
  int darker_ref_px = 8;
  double darker_min_width_rel = 0.8;
  double darker_max_range_m = 3.0;
};

// Index of an object type by name, or -1.
int objectTypeId(const ObjectOptions& objects, const std::string& name);

}  // namespace vsonar
