// Options of the radial model (SPEC §2.6, config section `model`).
#pragma once

#include "vsonar/result.hpp"

namespace vsonar {

struct ModelOptions {
  // Observations older than this are dropped in the motion update (Figure 4).
  double too_old_s = 4.0;
  // vsonar's addition to Figure 4 (docs/algorithm.md §6): a point within
  // keep_near_m of the robot's centre outlives too_old_s until it has moved
  // keep_near_moved_m in the robot's frame since it was last seen (odometry
  // drifts with motion, not with time; beside the body the camera cannot see it
  // again). 0: off, age alone as in the paper.
  double keep_near_m = 0.0;
  double keep_near_moved_m = 0.5;
  // Two points of neighbouring slices farther apart than this are not
  // connected: no points are filled in between them.
  double max_gap_m = 0.3;
  // Largest believable odometry step between two samples (OdometryTracker). A
  // walking robot moves a few centimetres per sample; a longer step is a reset,
  // a relocalisation or a corrupt log, and what the model remembers cannot be
  // carried across it: the model is cleared.
  double max_odometry_step_m = 0.5;
  double max_odometry_step_rad = 1.0;

  Status validate() const;
};

}  // namespace vsonar
