// The options of every stage, with their defaults (SPEC §3), gathered: each
// section's struct lives beside its stage (camera_options.hpp, color_options.hpp,
// object_options.hpp, scan_lines.hpp, model_options.hpp, behavior.hpp), so that
// a stage includes only its own options. io/ reads them from YAML; nothing here
// knows about files.
#pragma once

#include <cstdint>

#include "vsonar/behavior.hpp"
#include "vsonar/camera_options.hpp"
#include "vsonar/color_options.hpp"
#include "vsonar/model_options.hpp"
#include "vsonar/object_options.hpp"
#include "vsonar/result.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar {

struct Config {
  CameraOptions camera;
  ColorOptions colors;
  ObjectOptions objects;
  ScanOptions scan;
  ModelOptions model;
  BehaviorOptions behavior;
};

// Checks what the structs alone can: finite pose, unique non-empty class names
// and display colours, confidences in (0, 1], training options, and that every
// class named by `colors.unknown_class` and by `objects` is defined. The error
// names the offending key, e.g. "objects.types[2].best: class 'pink' is not defined".
Status validate(const Config& config);

// The type mask (bit t: type t) of behavior.avoid_types, as RadialModel's queries take it.
std::uint32_t avoidTypeMask(const Config& config);

}  // namespace vsonar
