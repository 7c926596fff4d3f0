#include "vsonar/color_table.hpp"

#include <algorithm>
#include <cstring>

namespace vsonar {

ColorTable::ColorTable(std::uint8_t fill) : boxes_(kSize, fill) {}

std::uint8_t ColorTable::maxClassId() const {
  return *std::max_element(boxes_.begin(), boxes_.end());
}

std::vector<int> ColorTable::boxCounts() const {
  std::vector<int> counts(std::size_t{maxClassId()} + 1, 0);
  for (std::uint8_t id : boxes_) ++counts[id];
  return counts;
}

namespace {

// 4:2:2 packed rows, one 32-bit load per pixel pair. With the pair's bytes at
// b0..b3 of w (little-endian), Y0, U, Y1, V sit at kY0..kV; the index of each
// pixel is (Y >> 4) << 12 | (U >> 2) << 6 | (V >> 2), built with shifts and
// masks instead of four byte loads (bench: classify vs classify_plain).
template <int kShift>
constexpr std::uint32_t shiftRight(std::uint32_t w) {
  if constexpr (kShift >= 0) {
    return w >> kShift;
  } else {
    return w << -kShift;
  }
}

template <int kY0, int kU, int kY1, int kV>
void classifyPacked422(const std::uint8_t* lut, const std::uint8_t* row, int width,
                       std::uint8_t* out) {
  static_assert(kY0 + kU + kY1 + kV == 6, "a permutation of byte offsets 0..3");
  for (int x = 0; x + 1 < width; x += 2, row += 4) {
    std::uint32_t w;
    std::memcpy(&w, row, 4);
    const std::uint32_t uv =
        (shiftRight<8 * kU - 4>(w) & 0xFC0u) | (shiftRight<8 * kV + 2>(w) & 0x3Fu);
    const std::uint32_t y0 = shiftRight<8 * kY0 + 4>(w) & 0xFu;
    const std::uint32_t y1 = shiftRight<8 * kY1 + 4>(w) & 0xFu;
    out[x] = lut[(y0 << 12) | uv];
    out[x + 1] = lut[(y1 << 12) | uv];
  }
}

}  // namespace

Status classifyImage(const ColorTable& table, const ImageView& image, std::uint8_t* labels,
                     std::ptrdiff_t labels_stride) {
  if (Status s = validate(image); !s) return s;
  const std::uint8_t* lut = table.data();
  for (int r = 0; r < image.height; ++r) {
    const std::uint8_t* row = image.data + image.stride_bytes * r;
    std::uint8_t* out = labels + labels_stride * r;
    switch (image.format) {
      case PixelFormat::kYuyv:
        classifyPacked422<0, 1, 2, 3>(lut, row, image.width, out);
        break;
      case PixelFormat::kUyvy:
        classifyPacked422<1, 0, 3, 2>(lut, row, image.width, out);
        break;
      case PixelFormat::kNv12: {
        const std::uint8_t* chroma =
            image.chroma != nullptr ? image.chroma : image.data + image.stride_bytes * image.height;
        const std::ptrdiff_t chroma_stride =
            image.chroma_stride_bytes != 0 ? image.chroma_stride_bytes : image.stride_bytes;
        const std::uint8_t* uv_row = chroma + chroma_stride * (r >> 1);
        for (int x = 0; x + 1 < image.width; x += 2) {
          const int uv = ((uv_row[x] >> 2) << 6) | (uv_row[x + 1] >> 2);
          out[x] = lut[((row[x] >> 4) << 12) | uv];
          out[x + 1] = lut[((row[x + 1] >> 4) << 12) | uv];
        }
        break;
      }
      case PixelFormat::kYuv444:
        for (int x = 0; x < image.width; ++x, row += 3) {
          out[x] = lut[ColorTable::index(row[0], row[1], row[2])];
        }
        break;
      case PixelFormat::kRgb:
        for (int x = 0; x < image.width; ++x, row += 3) {
          const Yuv p = rgbToYuv(row[0], row[1], row[2]);
          out[x] = lut[ColorTable::index(p.y, p.u, p.v)];
        }
        break;
    }
  }
  return okStatus();
}

}  // namespace vsonar
