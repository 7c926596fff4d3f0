#include "vsonar/io/vision_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <tuple>

#include "cv_image.hpp"
#include "json_util.hpp"

namespace vsonar::io {
namespace {

using internal::Json;
using internal::number;
using internal::round4;
using internal::round6;

}  // namespace

std::string visionJson(const ScanGeometry& geometry, const VisionFrame& frame,
                       const ObjectOptions& objects, double angle_increment_rad, bool one_line,
                       const std::string& image) {
  return visionJson(geometry.layout().width, geometry.layout().height, frame, objects,
                    angle_increment_rad, one_line, image);
}

std::string visionJson(int width, int height, const VisionFrame& frame,
                       const ObjectOptions& objects, double angle_increment_rad, bool one_line,
                       const std::string& image) {
  Json root;
  if (!image.empty()) root["image"] = image;
  root["width"] = width;
  root["height"] = height;
  root["angle_increment_rad"] = round6(angle_increment_rad);
  std::vector<int> order(static_cast<std::size_t>(frame.numRays()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return frame.ray(a).angle_rad < frame.ray(b).angle_rad; });
  Json rays = Json::array();
  for (int k : order) {
    const RayResult& r = frame.ray(k);
    if (!r.in_view) continue;
    Json ray;
    ray["angle_rad"] = round6(r.angle_rad);
    ray["visible_start_m"] = number(round4(r.visible_start_m));
    ray["visible_end_m"] = number(round4(r.visible_end_m));
    Json found = Json::object();
    for (int t = 0; t < frame.numTypes(); ++t) {
      const Detection& d = frame.at(k, t);
      if (!d.valid) continue;
      Json o;
      o["range_m"] = d.at_near_edge ? Json("-inf") : number(round4(d.range_m));
      o["x_m"] = number(round4(d.x_m));
      o["y_m"] = number(round4(d.y_m));
      o["u"] = d.u;
      o["v"] = d.v;
      found[objects.types[static_cast<std::size_t>(t)].name] = o;
    }
    ray["objects"] = found;
    rays.push_back(ray);
  }
  root["rays"] = rays;
  return (one_line ? root.dump() : root.dump(2)) + "\n";
}

RgbImage toRgb(const YuvImage& image) { return toRgb(image.view()); }

RgbImage toRgb(const ImageView& v) {
  RgbImage out;
  out.width = v.width;
  out.height = v.height;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      std::uint8_t* p = &out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3];
      yuvToRgb(pixelAt(v, x, y), p[0], p[1], p[2]);
    }
  }
  return out;
}

RgbImage drawSegmentation(const RgbImage& image, const std::vector<std::uint8_t>& labels,
                          const std::vector<ColorClass>& classes, int scale) {
  const RgbImage seg = renderLabels(labels, image.width, image.height, classes);
  cv::Mat left, right;
  cv::resize(internal::bgrFromRgb(image), left, cv::Size(), scale, scale, cv::INTER_NEAREST);
  cv::resize(internal::bgrFromRgb(seg), right, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const int gap = 8;
  // Below the pictures: the legend, a row per class present.
  std::vector<long long> counts(classes.size(), 0);
  for (std::uint8_t id : labels)
    if (id < counts.size()) ++counts[id];
  int present = 0;
  for (long long c : counts) present += c > 0;
  const int rows = (present + 3) / 4;  // four classes a row
  const int legend_h = 26 + 18 * rows;
  cv::Mat canvas(left.rows + legend_h, left.cols * 2 + gap, CV_8UC3, cv::Scalar(30, 30, 30));
  left.copyTo(canvas(cv::Rect(0, 0, left.cols, left.rows)));
  right.copyTo(canvas(cv::Rect(left.cols + gap, 0, right.cols, right.rows)));
  internal::drawLabel(canvas, "image", cv::Point(6, 16), 0.5);
  internal::drawLabel(canvas, "classes (colour table)", cv::Point(left.cols + gap + 6, 16), 0.5);
  int i = 0;
  const int col_w = canvas.cols / 4;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    if (counts[c] == 0) continue;
    const int x = 8 + (i % 4) * col_w, y = left.rows + 18 + 18 * (i / 4);
    cv::rectangle(canvas, cv::Rect(x, y - 11, 12, 12), internal::bgr(classes[c].display_rgb),
                  cv::FILLED);
    cv::rectangle(canvas, cv::Rect(x, y - 11, 12, 12), cv::Scalar(150, 150, 150), 1);
    char text[96];
    std::snprintf(text, sizeof text, "%s %.0f%%", classes[c].name.c_str(),
                  100.0 * counts[c] / static_cast<double>(labels.size()));
    internal::drawLabel(canvas, text, cv::Point(x + 18, y), 0.45);
    ++i;
  }
  return internal::rgbFromBgr(canvas);
}

int overlayScale(int width) { return std::max(1, (640 + width - 1) / std::max(1, width)); }

namespace {

// "0.83 m", "12.4 m", "-inf": a detection's range as the JSON has it, shorter.
std::string rangeText(const Detection& d) {
  if (d.at_near_edge) return "-inf";
  char text[32];
  std::snprintf(text, sizeof text, d.range_m < 10.0 ? "%.2f" : "%.1f", d.range_m);
  return text;
}

}  // namespace

RgbImage drawOverlay(const RgbImage& image, const ScanGeometry& geometry, const VisionFrame& frame,
                     const ObjectOptions& objects, int scale, const OverlayOptions& options) {
  const cv::Mat src(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat rgb;
  cv::resize(src, rgb, cv::Size(image.width * scale, image.height * scale), 0, 0,
             cv::INTER_NEAREST);
  cv::Mat canvas;
  cv::cvtColor(rgb, canvas, cv::COLOR_RGB2BGR);
  auto centre = [&](int u, int v) {
    return cv::Point(u * scale + scale / 2, v * scale + scale / 2);
  };
  cv::Mat lines = canvas.clone();
  std::vector<bool> type_seen(objects.types.size(), false);
  const int thick = std::max(1, scale / 3);
  const cv::Scalar seen(255, 255, 160), hidden(60, 60, 60);
  const int every = std::max(1, options.every_nth_ray);
  int in_view = 0;
  for (std::size_t k = 0; k < geometry.rays().size(); ++k) {
    const ScanRay& ray = geometry.rays()[k];
    if (!ray.in_view) continue;
    if (options.detections_only || in_view++ % every != 0) continue;
    const RayResult& r = frame.ray(static_cast<int>(k));
    const ScanPixel* px = geometry.pixels(ray);
    // Seen part light, the part behind the first occluding object dark. Pinhole
    // rays are drawn along their exact image, others through the pixel centres.
    std::uint32_t split = 0;
    while (split < ray.num_pixels && geometry.rangeAt(ray, split) <= r.visible_end_m + 1e-9)
      ++split;
    auto exact = [&](double u, double v) {
      return cv::Point2d((u + 0.5) * scale, (v + 0.5) * scale);
    };
    if (geometry.camera().placed() && geometry.camera().model().isPinhole() && ray.num_pixels > 1) {
      const cv::Point2d a = exact(ray.u_near, ray.v_near), b = exact(ray.u_far, ray.v_far);
      const double t = static_cast<double>(split) / ray.num_pixels;
      const cv::Point2d m = a + t * (b - a);
      cv::line(lines, a, m, seen, thick, cv::LINE_AA);
      cv::line(lines, m, b, hidden, thick, cv::LINE_AA);
      continue;
    }
    for (std::uint32_t i = 0; i + 1 < ray.num_pixels; ++i) {
      cv::line(lines, centre(px[i].u, px[i].v), centre(px[i + 1].u, px[i + 1].v),
               i < split ? seen : hidden, thick, cv::LINE_AA);
    }
  }
  cv::addWeighted(lines, 0.6, canvas, 0.4, 0.0, canvas);
  // The dots first (labels must not cover any), then the labels where they fit.
  const int dot = std::max(2, scale);
  std::vector<cv::Rect> taken;
  struct Label {
    cv::Point at;
    std::string text;
  };
  std::vector<Label> labels;
  for (int k = 0; k < frame.numRays(); ++k) {
    for (int t = 0; t < frame.numTypes(); ++t) {
      const Detection& d = frame.at(k, t);
      if (!d.valid) continue;
      type_seen[static_cast<std::size_t>(t)] = true;
      const cv::Scalar c = internal::bgr(objects.types[static_cast<std::size_t>(t)].display_rgb);
      const cv::Point p = centre(d.u, d.v);
      cv::circle(canvas, p, dot + 1, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
      cv::circle(canvas, p, dot, c, cv::FILLED, cv::LINE_AA);
      taken.emplace_back(p.x - dot - 1, p.y - dot - 1, 2 * dot + 3, 2 * dot + 3);
      labels.push_back({p, rangeText(d)});
    }
  }
  // The legend and the key take their corners before the labels.
  std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> legend;
  for (std::size_t t = 0; t < objects.types.size(); ++t) {
    if (type_seen[t]) legend.emplace_back(objects.types[t].name, objects.types[t].display_rgb);
  }
  internal::drawLegend(canvas, legend);
  int legend_w = 0;
  for (const auto& [name, rgb_] : legend) {
    int base = 0;
    legend_w = std::max(legend_w, 24 + cv::getTextSize(name, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1,
                                                       &base).width);
  }
  if (!legend.empty()) taken.emplace_back(0, 0, legend_w + 6, 17 * static_cast<int>(legend.size()) + 6);
  if (options.key && !options.detections_only && canvas.rows >= 120) {
    // Bottom left: a sample of each shade and what it means.
    const int y0 = canvas.rows - 26, y1 = canvas.rows - 9;
    int width = 0;
    for (const auto& [shade, text, y] :
         {std::tuple{seen, "floor seen", y0}, std::tuple{hidden, "behind the first obstacle", y1}}) {
      cv::line(canvas, cv::Point(8, y - 4), cv::Point(30, y - 4), cv::Scalar(0, 0, 0), thick + 2,
               cv::LINE_AA);
      cv::line(canvas, cv::Point(8, y - 4), cv::Point(30, y - 4), shade, thick, cv::LINE_AA);
      internal::drawLabel(canvas, text, cv::Point(36, y), 0.42);
      int base = 0;
      width = std::max(width, cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, &base).width);
    }
    taken.emplace_back(0, y0 - 16, 40 + width, canvas.rows - (y0 - 16));
  }
  if (options.ranges) {
    const double font = 0.4;
    for (const Label& l : labels) {
      int base = 0;
      const cv::Size size = cv::getTextSize(l.text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
      // Right of the dot, else left of it; skipped where neither fits.
      for (const int side : {1, -1}) {
        const int x = side > 0 ? l.at.x + dot + 3 : l.at.x - dot - 3 - size.width;
        const cv::Rect box(x - 1, l.at.y - size.height / 2 - 2, size.width + 2, size.height + 4);
        if (box.x < 0 || box.y < 0 || box.x + box.width > canvas.cols ||
            box.y + box.height > canvas.rows)
          continue;
        if (std::any_of(taken.begin(), taken.end(),
                        [&](const cv::Rect& r) { return (r & box).area() > 0; }))
          continue;
        internal::drawLabel(canvas, l.text, cv::Point(x, l.at.y + size.height / 2), font);
        taken.push_back(box);
        break;
      }
    }
  }
  return internal::rgbFromBgr(canvas);
}

}  // namespace vsonar::io
