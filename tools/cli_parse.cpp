#include "cli_parse.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "vsonar/image.hpp"

namespace vsonar::tools {

Result<io::ImageSize> parseImageSize(const std::string& text) {
  const Error bad{"size '" + text + "' is not WIDTHxHEIGHT with positive numbers, e.g. 640x480"};
  const std::size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return bad;
  // Digits only, each at most the image limit (no sscanf overflow).
  auto side = [&](const std::string& digits, int& out) {
    if (digits.empty() || digits.size() > 6 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      return false;
    out = std::stoi(digits);
    return out > 0;
  };
  io::ImageSize s;
  if (!side(text.substr(0, x), s.width) || !side(text.substr(x + 1), s.height)) return bad;
  if (std::string problem = imageSizeProblem(s.width, s.height); !problem.empty())
    return Error{"size '" + text + "': " + problem};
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
