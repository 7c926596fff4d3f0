#include "vsonar/color_table.hpp"

#include <algorithm>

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

// 4:2:2 packed rows: one U, V pair serves two pixels, so the UV part of the
// index is built once per pair. y0, y1, u, v are the byte offsets in a pair.
template <int kY0, int kY1, int kU, int kV>
void classifyPacked422(const std::uint8_t* lut, const std::uint8_t* row, int width,
                       std::uint8_t* out) {
  for (int x = 0; x + 1 < width; x += 2, row += 4) {
    const int uv = ((row[kU] >> 2) << 6) | (row[kV] >> 2);
    out[x] = lut[((row[kY0] >> 4) << 12) | uv];
    out[x + 1] = lut[((row[kY1] >> 4) << 12) | uv];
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
        classifyPacked422<0, 2, 1, 3>(lut, row, image.width, out);
        break;
      case PixelFormat::kUyvy:
        classifyPacked422<1, 3, 0, 2>(lut, row, image.width, out);
        break;
      case PixelFormat::kNv12: {
        const std::uint8_t* chroma = image.chroma != nullptr
                                         ? image.chroma
                                         : image.data + image.stride_bytes * image.height;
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
    }
  }
  return okStatus();
}

}  // namespace vsonar
