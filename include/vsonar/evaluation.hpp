// Scoring the vision pipeline against the truth (SPEC §4 `vsonar eval`): per
// ground ray, the true objects (from the simulator's exact geometry, or from a
// hand-labelled mask) against the pipeline's detections on the same ray.
//
//   truth on a ray    near ── line ── tape ──── box ▓▓▓▓ (hidden) ▓▓▓ ── wall
//   detections        near ── stripe ── ·  ──── unknown_obstacle ──────── wall
//
// Definitions (docs/algorithm.md §11 gives the reasons):
// - An *object* is a truth entry that is not line-like (a line, or tape whose
//   colour class is one of objects.ignore_classes) and whose near boundary the
//   camera sees (`seen`: not behind something else).
// - A *reported obstacle* is a valid detection of a type that occludes (the
//   stripe of the RoboCup preset does not: it is walked over).
// - An object is *found* when a reported obstacle on its ray lies within
//   `match_tolerance` (10 %) of its range; one at the near edge of the view
//   (REP 117 -inf) is an upper bound and finds any object whose range it is at
//   least 90 % of (where it stops being a false obstacle).
// - A ray is a *false obstacle* ray when its nearest reported obstacle is
//   closer than `false_below` (90 %) of its nearest object (+inf without one);
//   it is a *line taken for an obstacle* when that report lies within the
//   tolerance of a line-like truth on the ray.
// - Range errors are those of found objects (both ends measured, not at the
//   near edge), in pixels between the two ground points' images and relative
//   to the true range.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/result.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar {

// What a true object is, physically: the dataset's "kind".
enum class TruthKind : std::uint8_t { kWall, kObstacle, kRobot, kBall, kTape, kLine };
inline constexpr int kNumTruthKinds = 6;

const char* truthKindName(TruthKind kind);  // "wall", "obstacle", "robot", "ball", "tape", "line"
std::optional<TruthKind> parseTruthKind(const std::string& name);
// The kind a type's name suggests, for worlds that do not say: "wall" → wall,
// names holding "robot" → robot, "ball" → ball, "stripe" or "line" → line,
// "tape" → tape, anything else → obstacle.
TruthKind truthKindOfType(const std::string& type);

// One object type's first appearance on a ground ray: the range (m) of the first
// floor point the camera cannot see as free floor because of it.
struct TruthObject {
  std::string type;         // the object type of its surface (may be none of the config's)
  std::string color_class;  // the class a labeller gives its surface
  TruthKind kind = TruthKind::kObstacle;
  double range_m = std::numeric_limits<double>::quiet_NaN();
  // It covers or hides the floor already at the near end of the view: range_m
  // is that end, an upper bound (REP 117 -inf).
  bool near_edge = false;
  // Its near boundary is in sight: the floor point just before it is not
  // hidden by another object (or it is at the near edge).
  bool seen = true;
};

struct RayTruth {
  double angle_rad = 0.0;
  bool in_view = false;
  // The ground ray's part in the image, from its near end to the first solid
  // object or the far end of the view; NaN when not in view.
  double visible_start_m = std::numeric_limits<double>::quiet_NaN();
  double visible_end_m = std::numeric_limits<double>::quiet_NaN();
  std::vector<TruthObject> objects;  // nearest first, one per type
};

struct SceneTruth {
  std::vector<RayTruth> rays;
};

// Truth from a label image (a class id per pixel, row r at labels + r * stride;
// every id must be a class of `colors`): along each scan line of `geometry`, the
// first pixel of a class that is neither a floor class nor an ignore class is an
// obstacle (kind obstacle, type its class name) and ends the ray's visible part;
// the first pixel of an ignore class before it is a line. A label image cannot
// tell a white wall from a white line unless the lines have a class of their own.
SceneTruth truthFromLabels(const ScanGeometry& geometry, const std::uint8_t* labels,
                           std::ptrdiff_t stride, const ColorOptions& colors,
                           const ObjectOptions& objects);

struct EvalOptions {
  double match_tolerance = 0.10;  // |reported − true| <= this × true range: found
  double false_below = 0.90;      // nearest report < this × nearest object: false obstacle
  Status validate() const;
};

struct KindScore {
  int objects = 0;
  int found = 0;
};

// Where the pipeline went wrong on one ray, for pictures.
struct EvalMark {
  enum class What : std::uint8_t { kMissed, kFalseObstacle, kLineAsObstacle };
  What what = What::kMissed;
  int ray = 0;           // index into the pipeline's rays
  double angle_rad = 0.0;
  double range_m = 0.0;  // the missed object's, or the false report's range
  std::string label;     // the missed kind, or the reported type
  bool at_near_edge = false;  // a false report at the near end of the view (-inf)
};

struct SceneScore {
  std::string name;
  int rays_in_view = 0;
  int objects = 0;
  int found = 0;
  int false_obstacle_rays = 0;
  int lines_as_obstacles = 0;
  std::array<KindScore, kNumTruthKinds> by_kind{};
  std::vector<double> errors_px, errors_rel;  // of found objects
  // True kind ("floor" for a false obstacle where nothing is) → reported type
  // ("none" when nothing was reported) → count.
  std::map<std::string, std::map<std::string, int>> confusion;
  // Missed objects: true kind → the colour class most of the object's first
  // three scan pixels were classified as ("floor_green": the table took it for
  // floor) → count. Empty when the scorer was given no runs.
  std::map<std::string, std::map<std::string, int>> missed_seen_as;
  std::vector<EvalMark> marks;

  int misses() const { return objects - found; }
  // What ranks scenes worst first: missed objects plus false obstacle rays.
  int errors() const { return misses() + false_obstacle_rays; }
};

class Scorer {
 public:
  // Which types are reported obstacles and which classes are ignored, from the
  // config the pipeline runs with.
  static Result<Scorer> create(const Config& config, const EvalOptions& options = {});

  // Scores one frame: `geometry` and `frame` as the pipeline left them, the
  // truth of the same rays (matched by angle; truth rays the pipeline does not
  // have are left out). Pixel errors project both ground points with the
  // geometry's camera.
  // `runs`, if given, are the frame's classified scan lines (the pipeline's
  // ScanRuns): what each missed object was seen as (SceneScore::missed_seen_as).
  SceneScore score(const std::string& name, const ScanGeometry& geometry, const VisionFrame& frame,
                   const SceneTruth& truth, const ScanRuns* runs = nullptr) const;

  const EvalOptions& options() const { return options_; }

 private:
  Scorer() = default;
  bool lineLike(const TruthObject& t) const;

  EvalOptions options_;
  std::vector<std::string> type_names_;
  std::vector<bool> obstacle_type_;
  std::vector<std::string> ignore_classes_;
  std::vector<std::string> class_names_;
};

struct EvalSummary {
  int scenes = 0;
  int rays_in_view = 0;
  int objects = 0;
  int found = 0;
  double recall = 0.0;  // found / objects (0 without objects)
  std::array<KindScore, kNumTruthKinds> by_kind{};
  int false_obstacle_rays = 0;
  double false_obstacle_rate = 0.0;  // false_obstacle_rays / rays_in_view
  int lines_as_obstacles = 0;
  int range_samples = 0;
  double range_error_median_px = 0.0, range_error_p95_px = 0.0;
  double range_error_median_rel = 0.0, range_error_p95_rel = 0.0;
  std::map<std::string, std::map<std::string, int>> confusion;
  std::map<std::string, std::map<std::string, int>> missed_seen_as;
  std::vector<int> worst;  // indices into the scenes, most errors first (ties: by name)
};

EvalSummary summarize(const std::vector<SceneScore>& scenes);

}  // namespace vsonar
