// Image files in and out (SPEC §4 "Images").
//
//   PNG, JPEG (and what else OpenCV decodes)   RGB, converted to YUV with BT.601 (full range)
//   PNG holding Y, U, V in its R, G, B channels   the Tekkotsu / EasyTrain convention ("yuv-png")
//   raw .yuyv, .uyvy, .nv12 frames               need the size (--size WxH)
//
// Decoded frames are YuvImage values that own their bytes; view() wraps them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/image.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io {

enum class ImageFileFormat { kAuto, kRgb, kYuvPng, kYuyv, kUyvy, kNv12 };

// "auto", "rgb", "yuv-png", "yuyv", "uyvy", "nv12".
Result<ImageFileFormat> parseImageFileFormat(const std::string& name);
// kAuto resolved by the file name: .yuyv/.yuv422 → yuyv, .uyvy → uyvy, .nv12 → nv12, else rgb.
ImageFileFormat resolveImageFileFormat(ImageFileFormat format, const std::string& path);

struct ImageSize {
  int width = 0;
  int height = 0;
};

class YuvImage {
 public:
  YuvImage() = default;
  YuvImage(int width, int height, PixelFormat format, std::vector<std::uint8_t> bytes);

  int width() const { return width_; }
  int height() const { return height_; }
  PixelFormat format() const { return format_; }
  ImageView view() const;
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  int width_ = 0;
  int height_ = 0;
  PixelFormat format_ = PixelFormat::kYuv444;
  std::vector<std::uint8_t> bytes_;  // rows without padding
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // r, g, b per pixel, rows without padding
};

// Reads an image file into YUV. Raw formats need `size`; their file must hold
// exactly one frame of it. Truncated PNG/JPEG files are errors.
Result<YuvImage> readImage(const std::string& path, ImageFileFormat format,
                           std::optional<ImageSize> size = std::nullopt);

// Reads a PNG/JPEG as 8-bit RGB, as stored (label masks, overlays).
Result<RgbImage> readRgbImage(const std::string& path);

// RGB → YUV 4:4:4 with vsonar::rgbToYuv.
YuvImage rgbToYuvImage(const RgbImage& image);

// Encodes PNG and writes it whole or not at all.
Status writePng(const std::string& path, const RgbImage& image);

// Class ids drawn in their classes' display colours (ids without a class: black).
RgbImage renderLabels(const std::vector<std::uint8_t>& labels, int width, int height,
                      const std::vector<ColorClass>& classes);

}  // namespace vsonar::io
