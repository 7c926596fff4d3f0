// Image decoding (PNG, JPEG, Tekkotsu YUV-in-PNG, raw YUYV/NV12 with a size):
// any bytes give an image within the size limit or an error.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/image.hpp"
#include "vsonar/io/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using vsonar::io::ImageFileFormat;
  // The first byte picks how the rest is read.
  const int how = data[0] % 5;
  const char* ext[] = {".png", ".jpg", ".png", ".yuyv", ".nv12"};
  const ImageFileFormat format[] = {ImageFileFormat::kAuto, ImageFileFormat::kAuto,
                                    ImageFileFormat::kYuvPng, ImageFileFormat::kAuto,
                                    ImageFileFormat::kAuto};
  const std::string path = vsonar::fuzz::scratchFile(data + 1, size - 1, ext[how]);
  std::optional<vsonar::io::ImageSize> raw;
  if (how >= 3) raw = vsonar::io::ImageSize{2 * (1 + (data[0] >> 4)), 2 * (1 + (data[0] & 3))};
  const auto image = vsonar::io::readImage(path, format[how], raw);
  if (image) {
    vsonar::fuzz::check(vsonar::imageSizeProblem(image->width(), image->height()).empty(),
                        "a decoded image is within the limit");
    vsonar::fuzz::check(vsonar::validate(image->view()).ok(), "and a valid view");
  }
  return 0;
}
