// What `vsonar detect` writes: the JSON of SPEC §4 and the Figure-1 overlay
// (scan lines and detections drawn on the image).
#pragma once

#include <string>
#include <vector>

#include "vsonar/color_options.hpp"

#include "vsonar/io/image_io.hpp"
#include "vsonar/objects.hpp"
#include "vsonar/scan_lines.hpp"

namespace vsonar::io {

// {"width", "height", "angle_increment_rad", "rays": [{"angle_rad", "visible_start_m",
//  "visible_end_m", "objects": {TYPE: {"range_m", "x_m", "y_m", "u", "v"}}}]}
// One entry per ray in view, by increasing angle (right to left). Non-finite
// numbers follow REP 117 as strings: "inf", "-inf"; NaN as null. An object that
// reaches the near edge of the view has range_m "-inf" (x_m, y_m, u, v: its near
// edge). Two-space indented, one ray per block; or, with `one_line`, a single
// line (JSON lines, one image each); `image`, when given, is its "image" field.
std::string visionJson(const ScanGeometry& geometry, const VisionFrame& frame,
                       const ObjectOptions& objects, double angle_increment_rad,
                       bool one_line = false, const std::string& image = "");
// The same for an image of width x height (what the geometry gives above).
std::string visionJson(int width, int height, const VisionFrame& frame,
                       const ObjectOptions& objects, double angle_increment_rad,
                       bool one_line = false, const std::string& image = "");

// Every pixel of a frame as RGB (BT.601 full range), for pictures.
RgbImage toRgb(const YuvImage& image);
RgbImage toRgb(const ImageView& view);

// What drawOverlay draws besides the picture.
struct OverlayOptions {
  int every_nth_ray = 1;         // draw scan lines 0, N, 2N, ... in view (detections on all)
  bool detections_only = false;  // no scan lines, only the detections
  bool ranges = true;            // each detection's range beside it, where it fits
  bool key = true;               // the key of the line shades (bottom left)
};

// The paper's Figure 1: the image scaled up by `scale` (nearest neighbour), every
// scan line drawn (seen part light, beyond the first occluding object dark),
// every detection a dot in its type's display_rgb at its closest pixel, its
// range beside it where there is room (no label over another or over a dot),
// a legend of the types found (top left) and a key of the line shades (bottom
// left).
RgbImage drawOverlay(const RgbImage& image, const ScanGeometry& geometry, const VisionFrame& frame,
                     const ObjectOptions& objects, int scale, const OverlayOptions& options = {});

// vsonar classify --picture: the image and its classes side by side, each
// scaled up by `scale` (nearest neighbour, as the overlay), with a legend of the
// classes present and the share of the pixels each claims. `labels` holds a
// class id per pixel (row-major, width x height), ids index `classes`.
RgbImage drawSegmentation(const RgbImage& image, const std::vector<std::uint8_t>& labels,
                          const std::vector<ColorClass>& classes, int scale);

// The scale drawOverlay uses by default: the smallest integer that makes the
// picture at least 640 pixels wide.
int overlayScale(int width);

}  // namespace vsonar::io
