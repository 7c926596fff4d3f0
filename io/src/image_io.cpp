#include "vsonar/io/image_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cv_image.hpp"
#include "image_decode.hpp"
#include "vsonar/io/file_util.hpp"

namespace vsonar::io {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool startsWith(const std::string& bytes, const char* magic, std::size_t n) {
  return bytes.size() >= n && bytes.compare(0, n, magic, n) == 0;
}
bool isPng(const std::string& bytes) { return startsWith(bytes, "\x89PNG\r\n\x1a\n", 8); }
bool isJpeg(const std::string& bytes) { return startsWith(bytes, "\xff\xd8", 2); }

// Decoders of PNG and JPEG hand back partial images for truncated files (with a
// warning on stderr at best); a file that is cut short must be an error instead.
Status checkComplete(const std::string& bytes, const std::string& path) {
  static const char kIend[] = "IEND\xae\x42\x60\x82";
  if (isPng(bytes)) {
    if (bytes.size() < 8 + 12 || bytes.compare(bytes.size() - 8, 8, kIend, 8) != 0) {
      return Error{path + ": PNG is truncated (no IEND chunk at the end)"};
    }
  } else if (isJpeg(bytes)) {
    const std::size_t tail = bytes.size() > 64 ? bytes.size() - 64 : 0;
    if (bytes.find("\xff\xd9", tail) == std::string::npos) {
      return Error{path + ": JPEG is truncated (no end-of-image marker)"};
    }
  }
  return okStatus();
}

// The size a PNG or JPEG file declares in its header (IHDR; the first start of
// frame), read before anything is decoded: a small file may declare a huge
// image. False when the header does not say (left to the decoder).
bool declaredSize(const std::string& bytes, std::int64_t& width, std::int64_t& height) {
  auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(bytes[i]); };
  auto be = [&](std::size_t i, int n) {
    std::int64_t v = 0;
    for (int k = 0; k < n; ++k) v = (v << 8) | byte(i + static_cast<std::size_t>(k));
    return v;
  };
  if (isPng(bytes)) {
    if (bytes.size() < 24 || bytes.compare(12, 4, "IHDR") != 0) return false;
    width = be(16, 4);
    height = be(20, 4);
    return true;
  }
  if (!isJpeg(bytes)) return false;
  std::size_t i = 2;
  while (i + 9 < bytes.size()) {
    if (byte(i) != 0xff) return false;
    const std::uint8_t marker = byte(i + 1);
    if (marker == 0xff) {  // fill byte
      ++i;
      continue;
    }
    // SOF0..SOF15 but DHT (c4), JPG (c8) and DAC (cc): length, precision, height, width.
    if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc) {
      height = be(i + 5, 2);
      width = be(i + 7, 2);
      return true;
    }
    if (marker == 0xd8 || marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {
      i += 2;  // markers without a length
      continue;
    }
    i += 2 + static_cast<std::size_t>(be(i + 2, 2));
  }
  return false;
}

}  // namespace

Result<ImageFileFormat> parseImageFileFormat(const std::string& name) {
  if (name == "auto") return ImageFileFormat::kAuto;
  if (name == "rgb") return ImageFileFormat::kRgb;
  if (name == "yuv-png") return ImageFileFormat::kYuvPng;
  if (name == "yuyv") return ImageFileFormat::kYuyv;
  if (name == "uyvy") return ImageFileFormat::kUyvy;
  if (name == "nv12") return ImageFileFormat::kNv12;
  return Error{"unknown image format '" + name + "' (auto, rgb, yuv-png, yuyv, uyvy, nv12)"};
}

ImageFileFormat resolveImageFileFormat(ImageFileFormat format, const std::string& path) {
  if (format != ImageFileFormat::kAuto) return format;
  const std::string ext = lowerExtension(path);
  if (ext == ".yuyv" || ext == ".yuv422") return ImageFileFormat::kYuyv;
  if (ext == ".uyvy") return ImageFileFormat::kUyvy;
  if (ext == ".nv12") return ImageFileFormat::kNv12;
  return ImageFileFormat::kRgb;
}

YuvImage::YuvImage(int width, int height, PixelFormat format, std::vector<std::uint8_t> bytes)
    : width_(width), height_(height), format_(format), bytes_(std::move(bytes)) {}

ImageView YuvImage::view() const {
  ImageView v;
  v.data = bytes_.data();
  v.width = width_;
  v.height = height_;
  v.stride_bytes = minStrideBytes(format_, width_);
  v.format = format_;
  return v;
}

Result<RgbImage> readRgbImage(const std::string& path) {
  Result<std::string> bytes = readFileBytes(path);
  if (!bytes) return Error{bytes.error()};
  if (bytes->empty()) return Error{path + ": file is empty"};
  if (Status s = checkComplete(*bytes, path); !s) return Error{s.error()};
  // PNG and JPEG only (what vsonar documents), and only with a header that
  // says the size: other formats OpenCV could decode (PPM, BMP, TIFF) declare
  // sizes this does not read, and would be decoded unchecked.
  const bool png = isPng(*bytes);
  if (!png && !isJpeg(*bytes)) return Error{path + ": not an image file (PNG or JPEG)"};
  std::int64_t width = 0, height = 0;
  if (!declaredSize(*bytes, width, height))
    return Error{path + ": " + (png ? "PNG" : "JPEG") + " header without the image's size"};
  if (std::string problem = imageSizeProblem(width, height); !problem.empty())
    return Error{path + ": " + problem + " (from the file's header; nothing was decoded)"};
  return png ? internal::decodePng(*bytes, path) : internal::decodeJpeg(*bytes, path);
}

YuvImage rgbToYuvImage(const RgbImage& image) {
  std::vector<std::uint8_t> yuv(image.rgb.size());
  for (std::size_t i = 0; i + 2 < image.rgb.size(); i += 3) {
    const Yuv p = rgbToYuv(image.rgb[i], image.rgb[i + 1], image.rgb[i + 2]);
    yuv[i] = p.y;
    yuv[i + 1] = p.u;
    yuv[i + 2] = p.v;
  }
  return YuvImage(image.width, image.height, PixelFormat::kYuv444, std::move(yuv));
}

Result<YuvImage> readImage(const std::string& path, ImageFileFormat format,
                           std::optional<ImageSize> size) {
  format = resolveImageFileFormat(format, path);
  if (format == ImageFileFormat::kRgb || format == ImageFileFormat::kYuvPng) {
    Result<RgbImage> rgb = readRgbImage(path);
    if (!rgb) return Error{rgb.error()};
    if (size && (size->width != rgb->width || size->height != rgb->height)) {
      return Error{path + ": image is " + std::to_string(rgb->width) + "x" +
                   std::to_string(rgb->height) + ", not the " + std::to_string(size->width) + "x" +
                   std::to_string(size->height) + " given with --size"};
    }
    if (format == ImageFileFormat::kRgb) return rgbToYuvImage(*rgb);
    return YuvImage(rgb->width, rgb->height, PixelFormat::kYuv444, std::move(rgb->rgb));
  }

  const PixelFormat pixel_format = format == ImageFileFormat::kYuyv   ? PixelFormat::kYuyv
                                   : format == ImageFileFormat::kUyvy ? PixelFormat::kUyvy
                                                                      : PixelFormat::kNv12;
  const std::string name = pixelFormatName(pixel_format);
  if (!size) return Error{path + ": a raw " + name + " frame needs its size (--size WxH)"};
  ImageView probe;
  static const std::uint8_t kByte = 0;
  probe.data = &kByte;
  probe.width = size->width;
  probe.height = size->height;
  probe.format = pixel_format;
  probe.stride_bytes = minStrideBytes(pixel_format, size->width);
  if (Status s = validate(probe); !s) return Error{path + ": " + s.error()};
  const std::size_t expected = pixel_format == PixelFormat::kNv12
                                   ? static_cast<std::size_t>(size->width) * size->height * 3 / 2
                                   : static_cast<std::size_t>(size->width) * size->height * 2;
  Result<std::string> bytes = readFileBytes(path);
  if (!bytes) return Error{bytes.error()};
  if (bytes->size() != expected) {
    return Error{path + ": a " + std::to_string(size->width) + "x" + std::to_string(size->height) +
                 " " + name + " frame has " + std::to_string(expected) + " bytes, the file has " +
                 std::to_string(bytes->size())};
  }
  return YuvImage(size->width, size->height, pixel_format,
                  std::vector<std::uint8_t>(bytes->begin(), bytes->end()));
}

Status writePng(const std::string& path, const RgbImage& image) {
  const cv::Mat bgr = internal::bgrFromRgb(image);
  std::vector<std::uint8_t> encoded;
  try {
    if (!cv::imencode(".png", bgr, encoded)) return Error{path + ": PNG encoding failed"};
  } catch (const cv::Exception& e) {
    return Error{path + ": PNG encoding failed (" + e.msg + ")"};
  }
  return writeFileAtomic(path, std::string(encoded.begin(), encoded.end()));
}

RgbImage renderLabels(const std::vector<std::uint8_t>& labels, int width, int height,
                      const std::vector<ColorClass>& classes) {
  RgbImage out;
  out.width = width;
  out.height = height;
  out.rgb.assign(static_cast<std::size_t>(width) * height * 3, 0);
  for (std::size_t i = 0; i < labels.size() && i < static_cast<std::size_t>(width) * height; ++i) {
    if (labels[i] < classes.size()) {
      const auto& c = classes[labels[i]].display_rgb;
      std::copy(c.begin(), c.end(), out.rgb.begin() + 3 * i);
    }
  }
  return out;
}

}  // namespace vsonar::io
