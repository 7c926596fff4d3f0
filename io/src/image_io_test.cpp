#include "vsonar/io/image_io.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <random>
#include <zlib.h>

#include "test_paths.hpp"
#include "vsonar/io/file_util.hpp"

namespace vsonar::io {
namespace {

using vsonar::testing::ScratchDir;

RgbImage randomRgb(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  RgbImage img;
  img.width = w;
  img.height = h;
  img.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (auto& b : img.rgb) b = static_cast<std::uint8_t>(rng());
  return img;
}

void expectError(const Result<YuvImage>& r, const std::string& part) {
  ASSERT_FALSE(r.ok()) << "expected: " << part;
  EXPECT_NE(r.error().find(part), std::string::npos) << r.error();
}

TEST(ImageIo, PngRoundTripsExactlyAndConvertsToBt601Yuv) {
  ScratchDir dir;
  const RgbImage img = randomRgb(17, 9, 1);
  ASSERT_TRUE(writePng(dir / "a.png", img).ok());
  const RgbImage back = readRgbImage(dir / "a.png").value();
  EXPECT_EQ(back.width, 17);
  EXPECT_EQ(back.rgb, img.rgb);
  const YuvImage yuv = readImage(dir / "a.png", ImageFileFormat::kAuto).value();
  EXPECT_EQ(yuv.format(), PixelFormat::kYuv444);
  const Yuv p = pixelAt(yuv.view(), 5, 3);
  const std::size_t i = (3 * 17 + 5) * 3;
  const Yuv want = rgbToYuv(img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]);
  EXPECT_EQ(p.y, want.y);
  EXPECT_EQ(p.u, want.u);
  EXPECT_EQ(p.v, want.v);
  // yuv-png takes the channels as they are.
  const YuvImage raw = readImage(dir / "a.png", ImageFileFormat::kYuvPng).value();
  EXPECT_EQ(pixelAt(raw.view(), 5, 3).u, img.rgb[i + 1]);
}

TEST(ImageIo, JpegDecodes) {
  ScratchDir dir;
  cv::Mat grey(24, 32, CV_8UC3, cv::Scalar(90, 90, 90));
  ASSERT_TRUE(cv::imwrite(dir / "a.jpg", grey));
  const YuvImage y = readImage(dir / "a.jpg", ImageFileFormat::kAuto).value();
  EXPECT_EQ(y.width(), 32);
  EXPECT_NEAR(pixelAt(y.view(), 10, 10).y, 90, 2);
  EXPECT_NEAR(pixelAt(y.view(), 10, 10).u, 128, 2);
}

TEST(ImageIo, TruncatedAndUnreadableFilesAreErrors) {
  ScratchDir dir;
  ASSERT_TRUE(writePng(dir / "a.png", randomRgb(64, 64, 2)).ok());
  const std::string png = readFileBytes(dir / "a.png").value();
  ASSERT_TRUE(writeFileAtomic(dir / "cut.png", png.substr(0, png.size() / 2)).ok());
  expectError(readImage(dir / "cut.png", ImageFileFormat::kAuto), "PNG is truncated");

  cv::Mat noise(64, 64, CV_8UC3);
  cv::randu(noise, 0, 255);
  ASSERT_TRUE(cv::imwrite(dir / "a.jpg", noise));
  const std::string jpg = readFileBytes(dir / "a.jpg").value();
  ASSERT_TRUE(writeFileAtomic(dir / "cut.jpg", jpg.substr(0, jpg.size() * 2 / 3)).ok());
  expectError(readImage(dir / "cut.jpg", ImageFileFormat::kAuto), "JPEG is truncated");

  ASSERT_TRUE(writeFileAtomic(dir / "text.png", "hello, not an image").ok());
  expectError(readImage(dir / "text.png", ImageFileFormat::kAuto), "not an image file");
  ASSERT_TRUE(writeFileAtomic(dir / "empty.png", "").ok());
  expectError(readImage(dir / "empty.png", ImageFileFormat::kAuto), "empty");
  expectError(readImage(dir / "missing.png", ImageFileFormat::kAuto), "cannot open");
}

// Issue 15: a small file may declare a huge image; the size in its header is
// checked against the limit before anything is decoded (a 48 KB PNG once
// became 3 x 1.2 GB).
TEST(ImageIo, AHeaderOverTheSizeLimitIsRefusedBeforeDecoding) {
  ScratchDir dir;
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  const std::string iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  for (std::uint32_t side : {20000u, 8000u}) {  // a side over the limit; the pixels over it
    const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + "IHDR" +
                            be32(side) + be32(side) + std::string("\x08\x02\0\0\0", 5) +
                            be32(0) + iend;
    ASSERT_TRUE(writeFileAtomic(dir / "bomb.png", png).ok());
    expectError(readImage(dir / "bomb.png", ImageFileFormat::kAuto), "over the limit");
  }
  // A JPEG's first start of frame (after an APP0 segment): 20000 x 16.
  const std::string app0("\xff\xe0\x00\x10JFIF\0\x01\x01\0\0\x01\0\x01\0\0", 18);
  const std::string sof("\xff\xc0\x00\x11\x08\x00\x10\x4e\x20\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01", 19);
  ASSERT_TRUE(writeFileAtomic(dir / "bomb.jpg", std::string("\xff\xd8", 2) + app0 + sof +
                                                    std::string("\xff\xd9", 2))
                  .ok());
  expectError(readImage(dir / "bomb.jpg", ImageFileFormat::kAuto), "image size 20000x16");
  // A stray byte before the frame header (libjpeg would skip it and decode
  // unchecked), and formats whose header is not read (PPM): refused.
  ASSERT_TRUE(writeFileAtomic(dir / "stray.jpg", std::string("\xff\xd8", 2) + app0 + std::string(1, '\0') +
                                                     sof + std::string("\xff\xd9", 2))
                  .ok());
  expectError(readImage(dir / "stray.jpg", ImageFileFormat::kAuto), "header without the image's size");
  ASSERT_TRUE(writeFileAtomic(dir / "bomb.ppm", "P6 20000 20000 255\n").ok());
  expectError(readImage(dir / "bomb.ppm", ImageFileFormat::kAuto), "not an image file (PNG or JPEG)");
  // Images within it still decode (a real JPEG's header is read right).
  cv::Mat noise(48, 80, CV_8UC3);
  cv::randu(noise, 0, 255);
  ASSERT_TRUE(cv::imwrite(dir / "ok.jpg", noise));
  const Result<YuvImage> ok = readImage(dir / "ok.jpg", ImageFileFormat::kAuto);
  ASSERT_TRUE(ok.ok()) << ok.error();
  EXPECT_EQ(ok->width(), 80);
}

// The decoders (libpng, libjpeg directly) give OpenCV's IMREAD_COLOR pixels
// for every kind of PNG OpenCV writes (8 and 16 bits, grey, alpha) and for
// colour and grey JPEGs.
TEST(ImageIo, DecodesTheSamePixelsAsOpenCv) {
  ScratchDir dir;
  cv::setRNGSeed(7);
  struct Case {
    const char* name;
    int type;
  };
  for (const Case c : {Case{"rgb8.png", CV_8UC3}, Case{"grey8.png", CV_8UC1},
                       Case{"rgba8.png", CV_8UC4}, Case{"rgb16.png", CV_16UC3},
                       Case{"grey16.png", CV_16UC1}, Case{"rgb.jpg", CV_8UC3},
                       Case{"grey.jpg", CV_8UC1}}) {
    cv::Mat m(23, 37, c.type);
    cv::randu(m, 0, CV_MAT_DEPTH(c.type) == CV_16U ? 65535 : 255);
    ASSERT_TRUE(cv::imwrite(dir / c.name, m)) << c.name;
    const cv::Mat want = cv::imread(dir / c.name, cv::IMREAD_COLOR);
    const Result<RgbImage> got = readRgbImage(dir / c.name);
    ASSERT_TRUE(got.ok()) << c.name << ": " << got.error();
    ASSERT_EQ(got->width, want.cols) << c.name;
    ASSERT_EQ(got->height, want.rows) << c.name;
    int differ = 0;
    for (int y = 0; y < want.rows; ++y) {
      for (int x = 0; x < want.cols; ++x) {
        const cv::Vec3b b = want.at<cv::Vec3b>(y, x);
        const std::size_t i = (static_cast<std::size_t>(y) * want.cols + x) * 3;
        differ += got->rgb[i] != b[2] || got->rgb[i + 1] != b[1] || got->rgb[i + 2] != b[0];
      }
    }
    EXPECT_EQ(differ, 0) << c.name << ": pixels unlike OpenCV's";
  }
}

// A palette PNG with transparency (tRNS), the usual form of a label mask from
// an image editor: its palette's colours, the transparency dropped (as
// OpenCV's IMREAD_COLOR did), not "unexpected row layout".
TEST(ImageIo, APalettePngWithTransparencyGivesItsColours) {
  ScratchDir dir;
  auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  auto chunk = [&](const std::string& type, const std::string& data) {
    const std::string body = type + data;
    const uLong crc = crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                            static_cast<uInt>(body.size()));
    return be32(static_cast<std::uint32_t>(data.size())) + body +
           be32(static_cast<std::uint32_t>(crc));
  };
  // 4x2, 8-bit indices: row 0 = 0 1 0 1, row 1 = 1 1 0 0 (each row after its filter byte 0).
  const std::string raw("\0\0\1\0\1\0\1\1\0\0", 10);
  std::vector<Bytef> packed(compressBound(raw.size()));
  uLongf packed_size = packed.size();
  ASSERT_EQ(compress(packed.data(), &packed_size, reinterpret_cast<const Bytef*>(raw.data()),
                     raw.size()),
            Z_OK);
  const std::string png =
      std::string("\x89PNG\r\n\x1a\n", 8) +
      chunk("IHDR", be32(4) + be32(2) + std::string("\x08\x03\0\0\0", 5)) +
      chunk("PLTE", std::string("\x00\xa0\x00\xff\xff\xff", 6)) +  // floor green, white
      chunk("tRNS", std::string("\x00", 1)) +                            // index 0 transparent
      chunk("IDAT", std::string(reinterpret_cast<const char*>(packed.data()), packed_size)) +
      chunk("IEND", "");
  ASSERT_TRUE(writeFileAtomic(dir / "mask.png", png).ok());
  const Result<RgbImage> got = readRgbImage(dir / "mask.png");
  ASSERT_TRUE(got.ok()) << got.error();
  ASSERT_EQ(got->width, 4);
  ASSERT_EQ(got->height, 2);
  const std::vector<std::uint8_t> green{0, 160, 0}, white{255, 255, 255};
  const int index[8] = {0, 1, 0, 1, 1, 1, 0, 0};
  for (int i = 0; i < 8; ++i) {
    const std::vector<std::uint8_t> px(got->rgb.begin() + 3 * i, got->rgb.begin() + 3 * i + 3);
    EXPECT_EQ(px, index[i] == 0 ? green : white) << "pixel " << i;
  }
}

// Issue 15: a JPEG cut short with an end-of-image marker appended (so the file
// looks complete) used to decode with its lower part grey; and the libraries'
// own warning lines came out on stderr besides vsonar's error.
TEST(ImageIo, DamagedImagesAreOneErrorAndNothingOnStderr) {
  ScratchDir dir;
  cv::Mat noise(64, 64, CV_8UC3);
  cv::randu(noise, 0, 255);
  ASSERT_TRUE(cv::imwrite(dir / "a.jpg", noise));
  const std::string jpg = readFileBytes(dir / "a.jpg").value();
  const std::string cut = jpg.substr(0, jpg.size() / 2) + std::string("\xff\xd9", 2);
  ASSERT_TRUE(writeFileAtomic(dir / "cut.jpg", cut).ok());
  ASSERT_TRUE(writePng(dir / "a.png", randomRgb(16, 16, 3)).ok());
  std::string png = readFileBytes(dir / "a.png").value();
  std::string zero_width = png;
  zero_width.replace(16, 4, std::string(4, '\0'));  // IHDR width 0 (its CRC now wrong too)
  ASSERT_TRUE(writeFileAtomic(dir / "zero.png", zero_width).ok());
  // The IDAT chunk's data cut short, its length and the IEND kept.
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  std::string short_data = png.substr(0, idat + 4 + 10) + png.substr(png.size() - 12);
  ASSERT_TRUE(writeFileAtomic(dir / "short.png", short_data).ok());

  ::testing::internal::CaptureStderr();
  const Result<YuvImage> j = readImage(dir / "cut.jpg", ImageFileFormat::kAuto);
  const Result<YuvImage> z = readImage(dir / "zero.png", ImageFileFormat::kAuto);
  const Result<YuvImage> d = readImage(dir / "short.png", ImageFileFormat::kAuto);
  const std::string printed = ::testing::internal::GetCapturedStderr();
  expectError(j, "cut.jpg: the JPEG's image data is cut short or corrupt");
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.error().find("zero.png: "), std::string::npos) << z.error();
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().find("short.png: cannot decode the PNG"), std::string::npos) << d.error();
  EXPECT_EQ(printed, "") << "the decoders printed lines of their own";
}

TEST(ImageIo, RawFramesNeedTheirSizeAndExactLength) {
  ScratchDir dir;
  std::string frame(8 * 4 * 2, '\0');
  for (std::size_t i = 0; i < frame.size(); ++i) frame[i] = static_cast<char>(i);
  ASSERT_TRUE(writeFileAtomic(dir / "f.yuyv", frame).ok());
  const YuvImage y = readImage(dir / "f.yuyv", ImageFileFormat::kAuto, ImageSize{8, 4}).value();
  EXPECT_EQ(y.format(), PixelFormat::kYuyv);
  EXPECT_EQ(pixelAt(y.view(), 1, 0).y, 2);
  EXPECT_EQ(pixelAt(y.view(), 1, 0).v, 3);
  expectError(readImage(dir / "f.yuyv", ImageFileFormat::kAuto), "needs its size");
  expectError(readImage(dir / "f.yuyv", ImageFileFormat::kAuto, ImageSize{8, 5}),
              "has 80 bytes, the file has 64");
  expectError(readImage(dir / "f.yuyv", ImageFileFormat::kYuyv, ImageSize{7, 4}), "even width");
  const YuvImage u = readImage(dir / "f.yuyv", ImageFileFormat::kUyvy, ImageSize{8, 4}).value();
  EXPECT_EQ(pixelAt(u.view(), 1, 0).y, 3);
  ASSERT_TRUE(writeFileAtomic(dir / "f.nv12", std::string(8 * 4 * 3 / 2, 'a')).ok());
  EXPECT_TRUE(readImage(dir / "f.nv12", ImageFileFormat::kAuto, ImageSize{8, 4}).ok());
  expectError(readImage(dir / "f.nv12", ImageFileFormat::kNv12, ImageSize{8, 3}), "even height");
}

TEST(ImageIo, FormatParsing) {
  EXPECT_EQ(parseImageFileFormat("yuv-png").value(), ImageFileFormat::kYuvPng);
  EXPECT_FALSE(parseImageFileFormat("bmp").ok());
  EXPECT_EQ(resolveImageFileFormat(ImageFileFormat::kAuto, "a.UYVY"), ImageFileFormat::kUyvy);
  EXPECT_EQ(resolveImageFileFormat(ImageFileFormat::kAuto, "a.jpeg"), ImageFileFormat::kRgb);
}

TEST(ImageIo, RenderLabelsPaintsDisplayColours) {
  std::vector<ColorClass> classes(2);
  classes[1].display_rgb = {1, 2, 3};
  const RgbImage r = renderLabels({1, 0, 9}, 3, 1, classes);
  EXPECT_EQ(r.rgb, (std::vector<std::uint8_t>{1, 2, 3, 128, 128, 128, 0, 0, 0}));
}

}  // namespace
}  // namespace vsonar::io
