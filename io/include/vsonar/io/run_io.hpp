// What `vsonar run` (and the simulator) write per frame: one JSON line with the
// radial model, the REP-117 scan of the avoid set and the wander command, and
// model.png, the paper's Figure 6.
#pragma once

#include <string>
#include <vector>

#include "vsonar/behavior.hpp"
#include "vsonar/config.hpp"
#include "vsonar/io/image_io.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/radial_model.hpp"
#include "vsonar/sonar.hpp"

namespace vsonar::io {

struct RunRecord {
  int frame = 0;
  double t = 0.0;
  std::string name;     // file of the frame, or "frame N"
  bool vision = false;  // the frame went through the vision update
  int rays_in_view = 0;
  int detections = 0;
  bool has_odometry = false;  // odom_T_robot below is known
  double odom_x_m = 0.0, odom_y_m = 0.0, odom_theta_rad = 0.0;
  const RadialModel* model = nullptr;
  const std::vector<double>* scan = nullptr;  // REP 117, one per slice from angle 0
  WanderCommand command;
  std::vector<std::string> warnings;
};

// The record of a frame stamped `t` just given to `sonar` (or refused by it):
// whether it had vision, its rays in view and detections, the odometry, the
// model, the avoid set's scan (into `scan`, which the record points to) and the
// command at `t`. Warnings are the caller's to add.
RunRecord frameRecord(const VisualSonar& sonar, int frame, double t, std::string name,
                      std::vector<double>& scan);

// A warning of the sonar loop as vsonar run says it (on stderr and in the JSON
// lines) and vsonar sim --record writes it: "FRAME: text" for a frame's, and
// "ODOMETRY:LINE: t = T: what" for an odometry sample's (LINE: the warning's id,
// ODOMETRY: the odometry file's name).
std::string sonarWarningText(const SonarWarning& warning, const std::string& frame_name,
                             const std::string& odometry_name);

// One line (no newline), keys in this order:
//   {"frame": i, "t": s, "name": "...", "vision": true, "rays_in_view": n, "detections": n,
//    "odometry": {"x_m", "y_m", "theta_rad"} | null,
//    "scan": {"angle_min_rad": 0, "angle_increment_rad": a, "ranges": [r | "inf" | null, ...]},
//    "command": {"forward_mps", "turn_rad_s", "speed_fraction", "backing_up"},
//    "model": {"TYPE": [[angle_rad, x_m, y_m, last_seen_s], ...], ...},   (types with points)
//    "warnings": ["...", ...]}                                              (only when any)
std::string runJsonLine(const RunRecord& record, const ObjectOptions& objects);

struct ModelPictureOptions {
  int size_px = 640;
  // Half the side of the area drawn (m); 0: the scan's max range or the
  // farthest point, rounded up to the next 0.5 m ring.
  double radius_m = 0.0;
  double robot_length_m = 0.2;  // the AIBO's body
  double robot_width_m = 0.15;
  // Also drawn when given: the REP-117 scan (one range per slice from angle 0,
  // RadialModel's grid): +inf a short green tick at the edge (seen clear), NaN a
  // grey one (no knowledge), -inf a red dot by the robot (blocked at the near
  // edge; finite ranges are the points themselves); and the command, an arrow
  // to where it takes the robot in 2 s.
  const std::vector<double>* scan = nullptr;
  const WanderCommand* command = nullptr;
};

// The paper's Figure 6, seen from above, the robot's forward up: the robot's
// box, rings every 0.5 m, every remembered point in its type's display_rgb
// (fading with age towards too_old_s), and the camera's current view: the
// visible part of every ray in view of `last_frame` (null: none drawn), with
// the field of view's edges. A legend names the types drawn; a key says how
// points fade with age (and what the scan's marks mean, when it is drawn).
RgbImage drawModel(const RadialModel& model, const ObjectOptions& objects, double time_s,
                   double too_old_s, const VisionFrame* last_frame,
                   const ModelPictureOptions& options = {});

}  // namespace vsonar::io
