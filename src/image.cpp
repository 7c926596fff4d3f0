#include "vsonar/image.hpp"

#include <string>

namespace vsonar {

const char* pixelFormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kYuyv:
      return "yuyv";
    case PixelFormat::kUyvy:
      return "uyvy";
    case PixelFormat::kNv12:
      return "nv12";
    case PixelFormat::kYuv444:
      return "yuv444";
    case PixelFormat::kRgb:
      return "rgb";
  }
  return "unknown";
}

std::ptrdiff_t minStrideBytes(PixelFormat format, int width) {
  switch (format) {
    case PixelFormat::kYuyv:
    case PixelFormat::kUyvy:
      return std::ptrdiff_t{2} * width;
    case PixelFormat::kNv12:
      return width;
    case PixelFormat::kYuv444:
    case PixelFormat::kRgb:
      return std::ptrdiff_t{3} * width;
  }
  return 0;
}

void rgbToYuv422(const std::uint8_t* rgb, int width, int height, PixelFormat format,
                 std::uint8_t* out) {
  const bool yuyv = format == PixelFormat::kYuyv;
  const std::size_t pairs = static_cast<std::size_t>(width / 2) * static_cast<std::size_t>(height);
  for (std::size_t i = 0; i < pairs; ++i, rgb += 6, out += 4) {
    const Yuv a = rgbToYuv(rgb[0], rgb[1], rgb[2]);
    const Yuv b = rgbToYuv(rgb[3], rgb[4], rgb[5]);
    const auto u = static_cast<std::uint8_t>((a.u + b.u + 1) / 2);
    const auto v = static_cast<std::uint8_t>((a.v + b.v + 1) / 2);
    if (yuyv) {
      out[0] = a.y, out[1] = u, out[2] = b.y, out[3] = v;
    } else {
      out[0] = u, out[1] = a.y, out[2] = v, out[3] = b.y;
    }
  }
}

std::string imageSizeProblem(std::int64_t width, std::int64_t height) {
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  if (width <= 0 || height <= 0) return "image size " + size + " is empty";
  if (width > kMaxImageSide || height > kMaxImageSide || width * height > kMaxImagePixels) {
    return "image size " + size + " is over the limit of " + std::to_string(kMaxImageSide) +
           " pixels a side and " + std::to_string(kMaxImagePixels) + " pixels";
  }
  return "";
}

Status validate(const ImageView& image) {
  const std::string name = pixelFormatName(image.format);
  if (std::string problem = imageSizeProblem(image.width, image.height); !problem.empty()) {
    return Error{problem};
  }
  if (image.data == nullptr) return Error{"image has no pixel data"};
  const bool subsampled_x = image.format == PixelFormat::kYuyv ||
                            image.format == PixelFormat::kUyvy ||
                            image.format == PixelFormat::kNv12;
  if (subsampled_x && image.width % 2 != 0) {
    return Error{name + " needs an even width, got " + std::to_string(image.width)};
  }
  if (image.format == PixelFormat::kNv12 && image.height % 2 != 0) {
    return Error{"nv12 needs an even height, got " + std::to_string(image.height)};
  }
  const std::ptrdiff_t min_stride = minStrideBytes(image.format, image.width);
  if (image.stride_bytes < min_stride) {
    return Error{"stride of " + std::to_string(image.stride_bytes) + " bytes is below the " +
                 std::to_string(min_stride) + " that a " + std::to_string(image.width) + "-pixel " +
                 name + " row needs"};
  }
  // Scan pixels are addressed by 32-bit byte offsets.
  if (static_cast<std::uint64_t>(image.stride_bytes) * static_cast<std::uint64_t>(image.height) >
      std::uint64_t{0xFFFFFFFF}) {
    return Error{"the image's rows span more than 4 GiB (stride " +
                 std::to_string(image.stride_bytes) + " bytes x " + std::to_string(image.height) +
                 " rows)"};
  }
  if (image.format == PixelFormat::kNv12 && image.chroma_stride_bytes != 0 &&
      image.chroma_stride_bytes < image.width) {
    return Error{"nv12 chroma stride of " + std::to_string(image.chroma_stride_bytes) +
                 " bytes is below the width " + std::to_string(image.width)};
  }
  return okStatus();
}

}  // namespace vsonar
