// The options of every stage, with their defaults: the only place defaults live
// (SPEC §3). io/ reads them from YAML; nothing here knows about files.
//
// Sections so far: `camera` (camera_info and pose), `colors` (classes, table,
// training), `objects` (floor classes and the per-type rules of SPEC §2.5) and
// `scan` (ground angles and ranges of the scan lines).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/behavior.hpp"
#include "vsonar/camera.hpp"
#include "vsonar/model_options.hpp"
#include "vsonar/result.hpp"
#include "vsonar/scan_lines.hpp"
#include "vsonar/training.hpp"

namespace vsonar {

// robot_T_camera as URDF writes it (SPEC §1): the camera body frame (x along the
// optical axis, y left, z up) in base_footprint, xyz in metres and fixed-axis
// roll, pitch, yaw in radians. pitch > 0 looks down.
struct CameraPoseOptions {
  std::array<double, 3> xyz{0.0, 0.0, 0.25};
  std::array<double, 3> rpy{0.0, 0.35, 0.0};
};

// A matrix as ROS camera_info files write it: {rows, cols, data (row-major)}.
struct RosMatrix {
  int rows = 0;
  int cols = 0;
  std::vector<double> data;
};

// The keys of a ROS camera_info YAML file (camera_calibration_parsers).
// Defaults: an AIBO-like 176x144 camera with a 55 degree horizontal field of view.
struct CameraInfo {
  int image_width = 176;
  int image_height = 144;
  std::string camera_name;
  RosMatrix camera_matrix{3, 3, {169.05, 0.0, 87.5, 0.0, 169.05, 71.5, 0.0, 0.0, 1.0}};
  std::string distortion_model = "none";  // none, plumb_bob or equidistant
  RosMatrix distortion_coefficients{1, 0, {}};
  RosMatrix rectification_matrix{3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}};  // read, not used
  RosMatrix projection_matrix{
      3, 4, {169.05, 0, 87.5, 0, 0, 169.05, 71.5, 0, 0, 0, 1, 0}};  // read, not used
};

// Intrinsics from camera_info: K and D of the raw (distorted) image. Names the
// key that is wrong (e.g. "camera.camera_info.distortion_coefficients: plumb_bob
// needs 5 coefficients, got 4").
Result<CameraIntrinsics> toIntrinsics(const CameraInfo& info);

// The camera_info of `intrinsics` (the inverse of toIntrinsics; projection
// matrix [K | 0], identity rectification).
CameraInfo toCameraInfo(const CameraIntrinsics& intrinsics);

struct CameraOptions {
  CameraInfo camera_info;
  CameraPoseOptions pose;
};

// One symbolic colour class.
struct ColorClass {
  std::string name;
  // Colour of this class in label masks and segmented images; unique per class.
  std::array<std::uint8_t, 3> display_rgb{128, 128, 128};
  // Training: the share of a box's weight this class needs to win it.
  double confidence = 0.5;
  // Training: the lighting the class holds under, around its examples' (see
  // ShadeRange; 1, 1, 1: only what was labelled).
  ShadeRange shades;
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
  // The set is flat, not of this type, when more than this share of the pixels
  // right after it (as many as the set has, at least k) is floor: beyond a line
  // lies floor, above a wall stands whatever is behind it (1: off).
  double max_floor_after = 1.0;
  // `best` pixels of the set must be >= this times the floor pixels after it to
  // the end of the scan line (0: off; the rule before max_floor_after).
  double min_best_to_floor_after = 0.0;
  // A run of other classes of at most this many pixels between two runs of the
  // set is bridged: it joins the set, its pixels counted against `best` (sensor
  // noise inside an object; 0: the paper's sets, which any other pixel ends).
  int bridge_px = 0;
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
  ScanOptions scan;
  ModelOptions model;
  BehaviorOptions behavior;
};

// Checks what the structs alone can: finite pose, unique non-empty class names
// and display colours, confidences in (0, 1], training options, and that every
// class named by `colors.unknown_class` and by `objects` is defined. The error
// names the offending key, e.g. "objects.types[2].best: class 'pink' is not defined".
Status validate(const Config& config);

// Index of an object type by name, or -1.
int objectTypeId(const ObjectOptions& objects, const std::string& name);
// The type mask (bit t: type t) of behavior.avoid_types, as RadialModel's queries take it.
std::uint32_t avoidTypeMask(const Config& config);

// Trains a table with the classes (confidence, shades), unknown class and
// training options of `colors`.
Result<ColorTable> trainColorTable(const ColorExamples& examples, const ColorOptions& colors);

// Id of a class by name, or -1.
int classId(const ColorOptions& colors, const std::string& name);
// Id untrained boxes take (see ColorOptions::unknown_class).
int unknownClassId(const ColorOptions& colors);

}  // namespace vsonar
