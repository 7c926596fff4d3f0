// OpenCV <-> RgbImage for the io library's own sources (never installed).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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

}  // namespace vsonar::io::internal
