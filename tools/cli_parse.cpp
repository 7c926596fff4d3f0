#include "cli_parse.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace vsonar::tools {

Result<io::ImageSize> parseImageSize(const std::string& text) {
  io::ImageSize s;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 ||
      (x != 'x' && x != 'X') || s.width <= 0 || s.height <= 0) {
    return Error{"size '" + text + "' is not WIDTHxHEIGHT with positive numbers, e.g. 640x480"};
  }
  return s;
}

Result<std::vector<Point2>> parsePolygon(const std::string& text) {
  std::vector<double> values;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v)) {
      return Error{"polygon '" + text + "': '" + item + "' is not a number"};
    }
    values.push_back(v);
  }
  if (values.size() < 6 || values.size() % 2 != 0) {
    return Error{"polygon '" + text + "': expected x1,y1,x2,y2,x3,y3,... (three or more points)"};
  }
  std::vector<Point2> points;
  for (std::size_t i = 0; i < values.size(); i += 2) points.push_back({values[i], values[i + 1]});
  return points;
}

}  // namespace vsonar::tools
