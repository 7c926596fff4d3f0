// PNG and JPEG bytes to 8-bit RGB, with libpng and libjpeg (image_decode.cpp
// says why not OpenCV). Every failure is one error naming `path`; nothing is
// printed. EXIF orientation is not applied: the pixels stay on the sensor's
// grid, which is what a camera_info calibrates.
#pragma once

#include <string>

#include "vsonar/io/image_io.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io::internal {

Result<RgbImage> decodePng(const std::string& bytes, const std::string& path);
Result<RgbImage> decodeJpeg(const std::string& bytes, const std::string& path);

}  // namespace vsonar::io::internal
