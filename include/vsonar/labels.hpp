// Label images for training: one class id per pixel, kNoLabel where no example.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "vsonar/color_options.hpp"
#include "vsonar/result.hpp"
#include "vsonar/training.hpp"

namespace vsonar {

struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> ids;  // row-major, width * height, kNoLabel = no example
};

// Label image from a mask whose pixels are painted in the classes' display_rgb
// (r, g, b bytes per pixel, rows without padding). Pixels of any other colour
// carry no example.
LabelImage labelsFromMask(const std::uint8_t* rgb, int width, int height,
                          const std::vector<ColorClass>& classes);

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// Marks `class_id` on every pixel whose centre (x + 0.5, y + 0.5) lies inside
// the polygon (even-odd rule, image coordinates, vertices in order).
// Returns the number of pixels marked.
int fillPolygon(LabelImage& labels, const std::vector<Point2>& polygon, std::uint8_t class_id);

}  // namespace vsonar
