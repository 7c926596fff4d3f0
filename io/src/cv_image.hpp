// OpenCV <-> RgbImage for the io library's own sources (never installed).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vsonar/io/image_io.hpp"

namespace vsonar::io::internal {

// A copy of an 8-bit BGR Mat as RGB.
inline RgbImage rgbFromBgr(const cv::Mat& bgr) {
  RgbImage out;
  out.width = bgr.cols;
  out.height = bgr.rows;
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  cv::Mat rgb(out.height, out.width, CV_8UC3, out.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return out;
}

// An RgbImage as a BGR Mat (a copy).
inline cv::Mat bgrFromRgb(const RgbImage& image) {
  const cv::Mat rgb(image.height, image.width, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat out;
  cv::cvtColor(rgb, out, cv::COLOR_RGB2BGR);
  return out;
}

inline cv::Scalar bgr(const std::array<std::uint8_t, 3>& rgb) {
  return cv::Scalar(rgb[2], rgb[1], rgb[0]);
}

// Text readable on any background: dark outline, light fill.
inline void drawLabel(cv::Mat& canvas, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
}

// A legend in the top left corner: a swatch and the name of each entry.
inline void drawLegend(
    cv::Mat& canvas,
    const std::vector<std::pair<std::string, std::array<std::uint8_t, 3>>>& items) {
  int y = 18;
  for (const auto& [name, rgb] : items) {
    cv::rectangle(canvas, cv::Rect(6, y - 11, 12, 12), bgr(rgb), cv::FILLED);
    cv::rectangle(canvas, cv::Rect(6, y - 11, 12, 12), cv::Scalar(0, 0, 0), 1);
    drawLabel(canvas, name, cv::Point(24, y));
    y += 17;
  }
}

}  // namespace vsonar::io::internal
