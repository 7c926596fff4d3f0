// The options of every stage, with their defaults: the only place defaults live
// (SPEC §3). io/ reads them from YAML; nothing here knows about files.
//
// Sections so far: `camera` (the pose), `colors` (classes, table, training) and
// `objects` (which classes are floor, and the per-type rules of SPEC §2.5).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/result.hpp"
#include "vsonar/training.hpp"

namespace vsonar {

// robot_T_camera as URDF writes it (SPEC §1): the camera body frame (x along the
// optical axis, y left, z up) in base_footprint, xyz in metres and fixed-axis
// roll, pitch, yaw in radians. pitch > 0 looks down.
struct CameraPoseOptions {
  std::array<double, 3> xyz{0.0, 0.0, 0.25};
  std::array<double, 3> rpy{0.0, 0.35, 0.0};
};

struct CameraOptions {
  CameraPoseOptions pose;
};

// One symbolic colour class.
struct ColorClass {
  std::string name;
  // Colour of this class in label masks and segmented images; unique per class.
  std::array<std::uint8_t, 3> display_rgb{128, 128, 128};
  // Training: the share of a box's weight this class needs to win it.
  double confidence = 0.5;
};

struct ColorOptions {
  // Path of a Tekkotsu/CMVision .tm table; empty for none (e.g. before training).
  std::string table;
  // Path of a CMVision .col class list to take the classes from, instead of
  // `classes` (for tables made by Tekkotsu's tools). Empty for none.
  std::string col;
  // Name of the class untrained boxes take; empty means class id 0 (CMVision's
  // "unclassified" convention).
  std::string unknown_class;
  std::vector<ColorClass> classes;
  TrainingOptions training;
};

// Identification rule of one object type (SPEC §2.5, the paper's section II
// "Object detection"): the first continuous run of pixels made only of `ok`
// classes with at least `k` more pixels of `best` than of the other classes.
struct ObjectRule {
  std::string name;
  std::vector<std::string> ok;
  std::string best;
  int k = 5;
};

struct ObjectOptions {
  // Classes that are free floor. A floor may have several colours.
  std::vector<std::string> floor_classes;
  // Classes that neither block nor are floor (tape, field lines, ...).
  std::vector<std::string> ignore_classes;
  std::vector<ObjectRule> types;
};

struct Config {
  CameraOptions camera;
  ColorOptions colors;
  ObjectOptions objects;
};

// Checks what the structs alone can: finite pose, unique non-empty class names
// and display colours, confidences in (0, 1], training options, and that every
// class named by `colors.unknown_class` and by `objects` is defined. The error
// names the offending key, e.g. "objects.types[2].best: class 'pink' is not defined".
Status validate(const Config& config);

// Id of a class by name, or -1.
int classId(const ColorOptions& colors, const std::string& name);
// Id untrained boxes take (see ColorOptions::unknown_class).
int unknownClassId(const ColorOptions& colors);

}  // namespace vsonar
