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

  Status validate() const;
};

}  // namespace vsonar
