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
      return std::ptrdiff_t{3} * width;
  }
  return 0;
}

Status validate(const ImageView& image) {
  const std::string name = pixelFormatName(image.format);
  if (image.width <= 0 || image.height <= 0) {
    return Error{"image size " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                 " is empty"};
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
  if (image.format == PixelFormat::kNv12 && image.chroma_stride_bytes != 0 &&
      image.chroma_stride_bytes < image.width) {
    return Error{"nv12 chroma stride of " + std::to_string(image.chroma_stride_bytes) +
                 " bytes is below the width " + std::to_string(image.width)};
  }
  return okStatus();
}

}  // namespace vsonar
