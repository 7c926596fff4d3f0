// The colors section of the config (SPEC §3): the symbolic colour classes, the
// table and its training. Defaults live here (config.hpp gathers the sections).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/result.hpp"
#include "vsonar/training.hpp"

namespace vsonar {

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

// Trains a table with the classes (confidence, shades), unknown class and
// training options of `colors`.
Result<ColorTable> trainColorTable(const ColorExamples& examples, const ColorOptions& colors);

// Id of a class by name, or -1.
int classId(const ColorOptions& colors, const std::string& name);
// Id untrained boxes take (see ColorOptions::unknown_class).
int unknownClassId(const ColorOptions& colors);

}  // namespace vsonar
