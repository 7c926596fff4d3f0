#include "vsonar/io/vision_io.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgproc.hpp>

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

RgbImage toRgb(const YuvImage& image) {
  RgbImage out;
  out.width = image.width();
  out.height = image.height();
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  const ImageView v = image.view();
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      std::uint8_t* p = &out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3];
      yuvToRgb(pixelAt(v, x, y), p[0], p[1], p[2]);
    }
  }
  return out;
}

int overlayScale(int width) { return std::max(1, (640 + width - 1) / std::max(1, width)); }

RgbImage drawOverlay(const RgbImage& image, const ScanGeometry& geometry, const VisionFrame& frame,
                     const ObjectOptions& objects, int scale) {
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
  for (std::size_t k = 0; k < geometry.rays().size(); ++k) {
    const ScanRay& ray = geometry.rays()[k];
    if (!ray.in_view) continue;
    const RayResult& r = frame.ray(static_cast<int>(k));
    const ScanPixel* px = geometry.pixels(ray);
    // Seen part light, the part behind the first occluding object dark. Pinhole
    // rays are drawn along their exact image, others through the pixel centres.
    std::uint32_t split = 0;
    while (split < ray.num_pixels && geometry.rangeAt(ray, split) <= r.visible_end_m + 1e-9)
      ++split;
    const int thick = std::max(1, scale / 3);
    const cv::Scalar seen(255, 255, 160), hidden(60, 60, 60);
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
  for (int k = 0; k < frame.numRays(); ++k) {
    for (int t = 0; t < frame.numTypes(); ++t) {
      const Detection& d = frame.at(k, t);
      if (!d.valid) continue;
      type_seen[static_cast<std::size_t>(t)] = true;
      const cv::Scalar c = internal::bgr(objects.types[static_cast<std::size_t>(t)].display_rgb);
      cv::circle(canvas, centre(d.u, d.v), std::max(3, scale + 1), cv::Scalar(0, 0, 0), cv::FILLED,
                 cv::LINE_AA);
      cv::circle(canvas, centre(d.u, d.v), std::max(2, scale), c, cv::FILLED, cv::LINE_AA);
    }
  }
  // Legend: the types found in this frame.
  std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>> legend;
  for (std::size_t t = 0; t < objects.types.size(); ++t) {
    if (type_seen[t]) legend.emplace_back(objects.types[t].name, objects.types[t].display_rgb);
  }
  internal::drawLegend(canvas, legend);
  return internal::rgbFromBgr(canvas);
}

}  // namespace vsonar::io
