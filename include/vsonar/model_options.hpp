// Options of the radial model (SPEC §2.6, config section `model`).
#pragma once

#include "vsonar/result.hpp"

namespace vsonar {

struct ModelOptions {
  // Observations older than this are dropped in the motion update (Figure 4).
  double too_old_s = 4.0;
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
