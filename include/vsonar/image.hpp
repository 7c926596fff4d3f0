// Image views: a pointer, a size, a stride and a pixel format. Views never own
// their pixels, so OpenCV, ROS or V4L2 buffers are wrapped without copying.
//
// Pixel formats (all 8 bits per sample, YUV meaning Y'CbCr as cameras deliver):
//
//   kYuyv    packed 4:2:2, bytes Y0 U Y1 V per pixel pair (V4L2 YUYV, ROS yuv422_yuy2)
//   kUyvy    packed 4:2:2, bytes U Y0 V Y1 per pixel pair (ROS yuv422, AIBO camera)
//   kNv12    planar 4:2:0, a Y plane then an interleaved U V plane at half resolution
//   kYuv444  packed 4:4:4, bytes Y U V per pixel (what vsonar makes of PNG/JPEG input)
//   kRgb     packed RGB, bytes R G B per pixel (numpy / PIL order), each pixel read
//            turned into YUV by rgbToYuv: the same classes as its kYuv444 conversion,
//            without converting the pixels vision does not read
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "vsonar/result.hpp"

namespace vsonar {

enum class PixelFormat : std::uint8_t { kYuyv, kUyvy, kNv12, kYuv444, kRgb };

// The largest image vsonar takes, from a camera_info, a file's header or a
// stream's --size: 8192 pixels a side and 2^25 pixels in all (8K UHD fits).
// Checked before anything is allocated for it (docs/config.md).
inline constexpr int kMaxImageSide = 8192;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 25;

// "" when width x height is within the limits above, else why not.
std::string imageSizeProblem(std::int64_t width, std::int64_t height);

const char* pixelFormatName(PixelFormat format);

struct Yuv {
  std::uint8_t y = 0;
  std::uint8_t u = 0;
  std::uint8_t v = 0;
};

struct ImageView {
  const std::uint8_t* data = nullptr;  // first byte of row 0 (of the Y plane for kNv12)
  int width = 0;                       // pixels
  int height = 0;                      // pixels
  std::ptrdiff_t stride_bytes = 0;     // distance between rows (of the Y plane for kNv12)
  PixelFormat format = PixelFormat::kYuyv;
  // kNv12 only: the interleaved U V plane and its row distance. nullptr means
  // "right after the Y plane" (data + stride_bytes * height); 0 means stride_bytes.
  const std::uint8_t* chroma = nullptr;
  std::ptrdiff_t chroma_stride_bytes = 0;
};

// Bytes one row of the (luma) plane needs at least: the smallest legal stride.
std::ptrdiff_t minStrideBytes(PixelFormat format, int width);

// Checks a view before use: non-null data, positive size, even width for the
// 4:2:2 formats, even width and height for NV12, stride not below the minimum.
Status validate(const ImageView& image);

// RGB to Y'CbCr with the BT.601 coefficients at full range (the JFIF / JPEG
// convention: Y, U, V all span 0..255), rounded to nearest. This is how PNG and
// JPEG input is turned into YUV; see docs/algorithm.md for why full range.
inline Yuv rgbToYuv(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  // Fixed point with 16 fractional bits; constants are round(c * 65536).
  const int y = (19595 * r + 38470 * g + 7471 * b + 32768) >> 16;
  const int u = ((-11058 * r - 21710 * g + 32768 * b + 32768) >> 16) + 128;
  const int v = ((32768 * r - 27439 * g - 5329 * b + 32768) >> 16) + 128;
  auto clamp = [](int c) { return static_cast<std::uint8_t>(c < 0 ? 0 : (c > 255 ? 255 : c)); };
  return {clamp(y), clamp(u), clamp(v)};
}

// Pixel x of a row of a frame of format kFormat: `row` is the row of the Y
// plane (of the only plane), `uv_row` NV12's chroma row for it (unused
// otherwise). The decoder behind pixelAt and the smoothed scan's general mean
// (the scan's fast paths read whole pixel pairs; tests hold them to pixelAt).
template <PixelFormat kFormat>
inline Yuv pixelIn(const std::uint8_t* row, const std::uint8_t* uv_row, int x) {
  if constexpr (kFormat == PixelFormat::kYuyv) {
    const std::uint8_t* pair = row + 4 * (x >> 1);
    return {pair[(x & 1) << 1], pair[1], pair[3]};
  } else if constexpr (kFormat == PixelFormat::kUyvy) {
    const std::uint8_t* pair = row + 4 * (x >> 1);
    return {pair[1 + ((x & 1) << 1)], pair[0], pair[2]};
  } else if constexpr (kFormat == PixelFormat::kNv12) {
    const std::uint8_t* uv = uv_row + 2 * (x >> 1);
    return {row[x], uv[0], uv[1]};
  } else if constexpr (kFormat == PixelFormat::kYuv444) {
    const std::uint8_t* p = row + 3 * x;
    return {p[0], p[1], p[2]};
  } else {
    const std::uint8_t* p = row + 3 * x;
    return rgbToYuv(p[0], p[1], p[2]);
  }
}

// The YUV value at pixel (x, y). No bounds checks: the caller keeps x, y inside
// a validated view. Chroma of subsampled formats is shared by the pixel pair
// (and 2x2 block for NV12), as the sensor produced it.
inline Yuv pixelAt(const ImageView& image, int x, int y) {
  const std::uint8_t* row = image.data + image.stride_bytes * y;
  switch (image.format) {
    case PixelFormat::kYuyv:
      return pixelIn<PixelFormat::kYuyv>(row, nullptr, x);
    case PixelFormat::kUyvy:
      return pixelIn<PixelFormat::kUyvy>(row, nullptr, x);
    case PixelFormat::kNv12: {
      const std::uint8_t* chroma =
          image.chroma != nullptr ? image.chroma : image.data + image.stride_bytes * image.height;
      const std::ptrdiff_t chroma_stride =
          image.chroma_stride_bytes != 0 ? image.chroma_stride_bytes : image.stride_bytes;
      return pixelIn<PixelFormat::kNv12>(row, chroma + chroma_stride * (y >> 1), x);
    }
    case PixelFormat::kYuv444:
      return pixelIn<PixelFormat::kYuv444>(row, nullptr, x);
    case PixelFormat::kRgb:
      return pixelIn<PixelFormat::kRgb>(row, nullptr, x);
  }
  return {};
}


// Packed 4:2:2 (kYuyv: Y0 U Y1 V; kUyvy: U Y0 V Y1) from tightly packed RGB
// rows, with rgbToYuv; each pixel pair shares the mean of its chroma, rounded.
// `width` must be even; `out` holds height rows of 2 * width bytes. The one
// packer of vsonar (the simulator's camera, the ROS node's test images).
void rgbToYuv422(const std::uint8_t* rgb, int width, int height, PixelFormat format,
                 std::uint8_t* out);

// The inverse of rgbToYuv (BT.601, full range), rounded and clamped.
inline void yuvToRgb(Yuv p, std::uint8_t& r, std::uint8_t& g, std::uint8_t& b) {
  const double y = p.y, u = p.u - 128.0, v = p.v - 128.0;
  auto clamp = [](double c) {
    return static_cast<std::uint8_t>(c < 0 ? 0 : (c > 255 ? 255 : static_cast<int>(c + 0.5)));
  };
  r = clamp(y + 1.402 * v);
  g = clamp(y - 0.344136 * u - 0.714136 * v);
  b = clamp(y + 1.772 * u);
}

}  // namespace vsonar
