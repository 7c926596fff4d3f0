// The CMVision colour table (threshold map), SPEC §2.1 and the paper's section II
// "Segmentation": 4 bits of Y, 6 of U and 6 of V form a 16-bit index into a table
// of 65,536 symbolic class ids, so classifying a pixel is one table lookup.
//
//   index = (Y >> 4) << 12 | (U >> 2) << 6 | (V >> 2)        Y: 16 bins, U, V: 64 bins
//
// Class ids index the configured class list (ColorOptions::classes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vsonar/image.hpp"

namespace vsonar {

class ColorTable {
 public:
  static constexpr int kYBins = 16;
  static constexpr int kUBins = 64;
  static constexpr int kVBins = 64;
  static constexpr int kSize = kYBins * kUBins * kVBins;  // 65,536 boxes

  // A table whose every box holds `fill`.
  explicit ColorTable(std::uint8_t fill = 0);

  static constexpr std::uint16_t index(std::uint8_t y, std::uint8_t u, std::uint8_t v) {
    return static_cast<std::uint16_t>(((y >> 4) << 12) | ((u >> 2) << 6) | (v >> 2));
  }
  static constexpr int boxIndex(int y_bin, int u_bin, int v_bin) {
    return (y_bin * kUBins + u_bin) * kVBins + v_bin;
  }
  // The centre of box `b` (an index) in 8-bit YUV.
  static constexpr Yuv boxCentre(int b) {
    return {static_cast<std::uint8_t>(16 * (b / (kUBins * kVBins)) + 8),
            static_cast<std::uint8_t>(4 * ((b / kVBins) % kUBins) + 2),
            static_cast<std::uint8_t>(4 * (b % kVBins) + 2)};
  }

  std::uint8_t classify(std::uint8_t y, std::uint8_t u, std::uint8_t v) const {
    return boxes_[index(y, u, v)];
  }
  std::uint8_t classify(Yuv p) const { return classify(p.y, p.u, p.v); }

  std::uint8_t box(int y_bin, int u_bin, int v_bin) const {
    return boxes_[boxIndex(y_bin, u_bin, v_bin)];
  }
  void setBox(int y_bin, int u_bin, int v_bin, std::uint8_t class_id) {
    boxes_[boxIndex(y_bin, u_bin, v_bin)] = class_id;
  }

  // The 65,536 class ids in index order ([y][u][v], v fastest).
  const std::uint8_t* data() const { return boxes_.data(); }
  std::uint8_t* data() { return boxes_.data(); }

  // The largest class id any box holds.
  std::uint8_t maxClassId() const;
  // How many boxes hold each class id (index = id, size = maxClassId() + 1).
  std::vector<int> boxCounts() const;

  bool operator==(const ColorTable& other) const { return boxes_ == other.boxes_; }
  bool operator!=(const ColorTable& other) const { return !(*this == other); }

 private:
  std::vector<std::uint8_t> boxes_;
};

// Classifies every pixel of `image` into `labels` (row r starts at
// labels + r * labels_stride, width bytes each). One table lookup per pixel,
// no allocation. The image must pass validate(); returns its error otherwise.
Status classifyImage(const ColorTable& table, const ImageView& image, std::uint8_t* labels,
                     std::ptrdiff_t labels_stride);

}  // namespace vsonar
