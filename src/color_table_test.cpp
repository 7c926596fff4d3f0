#include "vsonar/color_table.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace vsonar {
namespace {

ColorTable randomTable(unsigned seed) {
  std::mt19937 rng(seed);
  ColorTable t;
  for (int i = 0; i < ColorTable::kSize; ++i) t.data()[i] = static_cast<std::uint8_t>(rng() % 7);
  return t;
}

TEST(ColorTable, IndexUsesFourBitsOfYAndSixOfUAndV) {
  EXPECT_EQ(ColorTable::index(0, 0, 0), 0);
  EXPECT_EQ(ColorTable::index(255, 255, 255), 65535);
  EXPECT_EQ(ColorTable::index(0x10, 0, 0), 1 << 12);
  EXPECT_EQ(ColorTable::index(0x0f, 0x03, 0x03), 0);  // low bits are dropped
  EXPECT_EQ(ColorTable::index(0, 0x04, 0), 1 << 6);
  EXPECT_EQ(ColorTable::index(0, 0, 0x04), 1);
  EXPECT_EQ(ColorTable::boxIndex(1, 2, 3), ColorTable::index(16, 8, 12));
}

TEST(ColorTable, BoxCountsAndMaxId) {
  ColorTable t(2);
  t.setBox(3, 4, 5, 6);
  EXPECT_EQ(t.maxClassId(), 6);
  const std::vector<int> counts = t.boxCounts();
  ASSERT_EQ(counts.size(), 7u);
  EXPECT_EQ(counts[2], ColorTable::kSize - 1);
  EXPECT_EQ(counts[6], 1);
  EXPECT_EQ(t.box(3, 4, 5), 6);
}

// Every fast path of classifyImage agrees with one lookup of pixelAt per pixel,
// for every format, with padded strides.
TEST(ClassifyImage, EqualsPerPixelLookupForEveryFormat) {
  const ColorTable table = randomTable(7);
  std::mt19937 rng(11);
  const int w = 38, h = 12;
  for (PixelFormat f :
       {PixelFormat::kYuyv, PixelFormat::kUyvy, PixelFormat::kNv12, PixelFormat::kYuv444,
        PixelFormat::kRgb}) {
    const std::ptrdiff_t stride = minStrideBytes(f, w) + 5;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(stride) * h * 2);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
    ImageView v;
    v.data = bytes.data();
    v.width = w;
    v.height = h;
    v.stride_bytes = stride;
    v.format = f;
    std::vector<std::uint8_t> labels(static_cast<std::size_t>(w + 3) * h, 99);
    ASSERT_TRUE(classifyImage(table, v, labels.data(), w + 3).ok()) << pixelFormatName(f);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(labels[y * (w + 3) + x], table.classify(pixelAt(v, x, y)))
            << pixelFormatName(f) << " at " << x << "," << y;
      }
      for (int x = w; x < w + 3; ++x) ASSERT_EQ(labels[y * (w + 3) + x], 99) << "wrote past row";
    }
  }
}

TEST(ClassifyImage, RejectsAnInvalidViewWithoutWriting) {
  const ColorTable table(1);
  std::vector<std::uint8_t> bytes(64);
  ImageView v;
  v.data = bytes.data();
  v.width = 3;  // odd: not YUYV
  v.height = 2;
  v.stride_bytes = 8;
  v.format = PixelFormat::kYuyv;
  std::vector<std::uint8_t> labels(6, 42);
  const Status s = classifyImage(table, v, labels.data(), 3);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("even width"), std::string::npos);
  for (std::uint8_t l : labels) EXPECT_EQ(l, 42);
}

}  // namespace
}  // namespace vsonar
