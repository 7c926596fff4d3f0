#include "vsonar/labels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

namespace vsonar {

LabelImage labelsFromMask(const std::uint8_t* rgb, int width, int height,
                          const std::vector<ColorClass>& classes) {
  LabelImage out;
  out.width = width;
  out.height = height;
  out.ids.assign(static_cast<std::size_t>(width) * height, kNoLabel);
  std::map<std::array<std::uint8_t, 3>, std::uint8_t> by_colour;
  for (std::size_t i = 0; i < classes.size() && i < kNoLabel; ++i) {
    by_colour.emplace(classes[i].display_rgb, static_cast<std::uint8_t>(i));
  }
  std::array<std::uint8_t, 3> last{};
  std::uint8_t last_id = kNoLabel;
  bool have_last = false;
  for (std::size_t i = 0; i < out.ids.size(); ++i) {
    const std::array<std::uint8_t, 3> c{rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]};
    if (!have_last || c != last) {  // masks are mostly runs of one colour
      const auto it = by_colour.find(c);
      last_id = it == by_colour.end() ? kNoLabel : it->second;
      last = c;
      have_last = true;
    }
    out.ids[i] = last_id;
  }
  return out;
}

int fillPolygon(LabelImage& labels, const std::vector<Point2>& polygon, std::uint8_t class_id) {
  if (polygon.size() < 3) return 0;
  int marked = 0;
  std::vector<double> crossings;
  for (int y = 0; y < labels.height; ++y) {
    const double cy = y + 0.5;
    crossings.clear();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Point2& a = polygon[i];
      const Point2& b = polygon[(i + 1) % polygon.size()];
      if ((a.y <= cy) != (b.y <= cy)) {
        crossings.push_back(a.x + (cy - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
      // Pixel x is inside when crossings[i] <= x + 0.5 < crossings[i + 1].
      // Clamped to the row before the cast: a vertex may lie far off the image
      // (a crossing of such edges may even be NaN: then 0).
      auto column = [&](double c) {
        c = std::ceil(c - 0.5);
        return c > 0.0 ? (c < labels.width ? static_cast<int>(c) : labels.width) : 0;
      };
      const int x0 = column(crossings[i]);
      const int x1 = column(crossings[i + 1]);
      for (int x = x0; x < x1; ++x) {
        labels.ids[static_cast<std::size_t>(y) * labels.width + x] = class_id;
        ++marked;
      }
    }
  }
  return marked;
}

}  // namespace vsonar
