// Command-line values that are more than one number: image sizes (WxH) and
// polygons. The tools' business, not the library's.
#pragma once

#include <string>
#include <vector>

#include "vsonar/io/image_io.hpp"
#include "vsonar/labels.hpp"
#include "vsonar/result.hpp"

namespace vsonar::tools {

// "640x480" → {640, 480}.
Result<io::ImageSize> parseImageSize(const std::string& text);

// "x1,y1,x2,y2,x3,y3[,...]" → vertices (at least three).
Result<std::vector<Point2>> parsePolygon(const std::string& text);

}  // namespace vsonar::tools
