#include "vsonar/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace vsonar {
namespace {

ImageView view(const std::vector<std::uint8_t>& bytes, int w, int h, std::ptrdiff_t stride,
               PixelFormat f) {
  ImageView v;
  v.data = bytes.data();
  v.width = w;
  v.height = h;
  v.stride_bytes = stride;
  v.format = f;
  return v;
}

TEST(ImageView, ValidateRejectsBadViews) {
  std::vector<std::uint8_t> bytes(1000);
  EXPECT_TRUE(validate(view(bytes, 4, 2, 8, PixelFormat::kYuyv)).ok());
  const Status odd = validate(view(bytes, 5, 2, 10, PixelFormat::kYuyv));
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().find("even width"), std::string::npos) << odd.error();
  EXPECT_FALSE(validate(view(bytes, 5, 2, 10, PixelFormat::kUyvy)).ok());
  const Status stride = validate(view(bytes, 4, 2, 7, PixelFormat::kYuyv));
  ASSERT_FALSE(stride.ok());
  EXPECT_NE(stride.error().find("stride of 7 bytes"), std::string::npos) << stride.error();
  EXPECT_FALSE(validate(view(bytes, 4, 3, 4, PixelFormat::kNv12)).ok());  // odd height
  EXPECT_FALSE(validate(view(bytes, 0, 3, 4, PixelFormat::kYuv444)).ok());
  EXPECT_FALSE(validate(view({}, 4, 2, 8, PixelFormat::kYuyv)).ok());  // no data
  EXPECT_TRUE(validate(view(bytes, 5, 3, 15, PixelFormat::kYuv444)).ok());
  EXPECT_FALSE(validate(view(bytes, 5, 3, 14, PixelFormat::kYuv444)).ok());
}

TEST(ImageView, PixelAtReadsEveryFormat) {
  // Two rows of two pixels, with 3 padding bytes per row to exercise the stride.
  const std::vector<std::uint8_t> yuyv{10, 20, 11, 30, 0, 0, 0, 12, 21, 13, 31, 0, 0, 0};
  const ImageView a = view(yuyv, 2, 2, 7, PixelFormat::kYuyv);
  EXPECT_EQ(pixelAt(a, 1, 0).y, 11);
  EXPECT_EQ(pixelAt(a, 1, 0).u, 20);
  EXPECT_EQ(pixelAt(a, 1, 0).v, 30);
  EXPECT_EQ(pixelAt(a, 0, 1).y, 12);
  EXPECT_EQ(pixelAt(a, 0, 1).v, 31);

  const std::vector<std::uint8_t> uyvy{20, 10, 30, 11};
  const ImageView b = view(uyvy, 2, 1, 4, PixelFormat::kUyvy);
  EXPECT_EQ(pixelAt(b, 0, 0).y, 10);
  EXPECT_EQ(pixelAt(b, 1, 0).y, 11);
  EXPECT_EQ(pixelAt(b, 1, 0).u, 20);
  EXPECT_EQ(pixelAt(b, 1, 0).v, 30);

  // NV12 4x2: Y plane then one UV row for both luma rows.
  const std::vector<std::uint8_t> nv12{1, 2, 3, 4, 5, 6, 7, 8, 100, 200, 101, 201};
  const ImageView c = view(nv12, 4, 2, 4, PixelFormat::kNv12);
  EXPECT_EQ(pixelAt(c, 3, 1).y, 8);
  EXPECT_EQ(pixelAt(c, 3, 1).u, 101);
  EXPECT_EQ(pixelAt(c, 3, 1).v, 201);
  EXPECT_EQ(pixelAt(c, 0, 1).u, 100);

  const std::vector<std::uint8_t> yuv{1, 2, 3, 4, 5, 6};
  const ImageView d = view(yuv, 2, 1, 6, PixelFormat::kYuv444);
  EXPECT_EQ(pixelAt(d, 1, 0).y, 4);
  EXPECT_EQ(pixelAt(d, 1, 0).v, 6);
}

TEST(RgbToYuv, MatchesBt601FullRangeWithinRounding) {
  for (int r = 0; r < 256; r += 15) {
    for (int g = 0; g < 256; g += 17) {
      for (int b = 0; b < 256; b += 13) {
        const double y = 0.299 * r + 0.587 * g + 0.114 * b;
        const double u = 128 - 0.168736 * r - 0.331264 * g + 0.5 * b;
        const double v = 128 + 0.5 * r - 0.418688 * g - 0.081312 * b;
        const Yuv p = rgbToYuv(r, g, b);
        EXPECT_LE(std::abs(p.y - std::clamp(y, 0.0, 255.0)), 0.51) << r << " " << g << " " << b;
        EXPECT_LE(std::abs(p.u - std::clamp(u, 0.0, 255.0)), 0.51) << r << " " << g << " " << b;
        EXPECT_LE(std::abs(p.v - std::clamp(v, 0.0, 255.0)), 0.51) << r << " " << g << " " << b;
      }
    }
  }
  const Yuv grey = rgbToYuv(77, 77, 77);
  EXPECT_EQ(grey.y, 77);
  EXPECT_EQ(grey.u, 128);
  EXPECT_EQ(grey.v, 128);
}

// The one 4:2:2 packer: both byte orders, luma per pixel, chroma the rounded
// mean of the pair's, row after row.
TEST(RgbToYuv422, PacksBothOrdersWithThePairsMeanChroma) {
  const std::vector<std::uint8_t> rgb = {255, 0, 0, 0, 0, 255,     // row 0: red, blue
                                         10, 200, 30, 10, 200, 31};  // row 1: two greens
  std::vector<std::uint8_t> yuyv(8), uyvy(8);
  rgbToYuv422(rgb.data(), 2, 2, PixelFormat::kYuyv, yuyv.data());
  rgbToYuv422(rgb.data(), 2, 2, PixelFormat::kUyvy, uyvy.data());
  for (int row = 0; row < 2; ++row) {
    const std::uint8_t* p = rgb.data() + 6 * row;
    const Yuv a = rgbToYuv(p[0], p[1], p[2]), b = rgbToYuv(p[3], p[4], p[5]);
    const int u = (a.u + b.u + 1) / 2, v = (a.v + b.v + 1) / 2;
    const std::uint8_t* q = yuyv.data() + 4 * row;
    EXPECT_EQ(q[0], a.y);
    EXPECT_EQ(q[1], u);
    EXPECT_EQ(q[2], b.y);
    EXPECT_EQ(q[3], v);
    const std::uint8_t* r = uyvy.data() + 4 * row;
    EXPECT_EQ(r[0], u);
    EXPECT_EQ(r[1], a.y);
    EXPECT_EQ(r[2], v);
    EXPECT_EQ(r[3], b.y);
  }
  EXPECT_NE(yuyv[1], yuyv[5]) << "each row its own chroma";
  EXPECT_GT(yuyv[0], yuyv[2]) << "red is brighter than blue";
}

}  // namespace
}  // namespace vsonar
