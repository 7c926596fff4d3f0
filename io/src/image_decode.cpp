// PNG and JPEG decoding with libpng and libjpeg directly (not OpenCV's
// imdecode), for two reasons (issue 15): their default handlers print their own
// lines on stderr besides vsonar's one-line error, and OpenCV hands back a JPEG
// whose scan data was cut short (an end-of-image marker appended) filled with
// grey, with a warning at best. Here every message of the libraries lands in the
// error, and a JPEG with missing or corrupt entropy data is an error.
//
// Both libraries report a fatal error by calling back, and the callback
// longjmp()s out: the functions with setjmp hold no C++ object of their own,
// only what the caller passes by reference, so no destructor is skipped.
#include "image_decode.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>  // before jpeglib.h, which uses FILE
#include <cstring>

#include <jpeglib.h>
#include <jerror.h>  // the warning codes

#include "vsonar/image.hpp"

namespace vsonar::io::internal {
namespace {

// ---- PNG ------------------------------------------------------------------------
struct PngState {
  const std::string* bytes = nullptr;
  std::size_t pos = 0;
  std::jmp_buf jump;
  char error[256] = {0};
  char warning[256] = {0};  // the first one: it often says why the error came
  png_structp png = nullptr;
  png_infop info = nullptr;
};

void onPngError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(s->error, sizeof s->error, "%s", message);
  std::longjmp(s->jump, 1);
}

void onPngWarning(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngState*>(png_get_error_ptr(png));
  if (s->warning[0] == '\0') std::snprintf(s->warning, sizeof s->warning, "%s", message);
}

void readPngBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngState*>(png_get_io_ptr(png));
  if (n > s->bytes->size() - s->pos) png_error(png, "the file ends inside the image data");
  std::memcpy(out, s->bytes->data() + s->pos, n);
  s->pos += n;
}

// 8-bit RGB whatever the PNG holds, as OpenCV's IMREAD_COLOR gives it: 16 bits
// cut to 8, palette and grey expanded, alpha dropped (not composited), no gamma.
bool decodePngInto(PngState& s, RgbImage& out, std::vector<png_bytep>& rows) {
  if (setjmp(s.jump)) return false;
  png_set_read_fn(s.png, &s, readPngBytes);
  png_set_user_limits(s.png, kMaxImageSide, kMaxImageSide);
  png_read_info(s.png, s.info);
  const png_uint_32 width = png_get_image_width(s.png, s.info);
  const png_uint_32 height = png_get_image_height(s.png, s.info);
  const int depth = png_get_bit_depth(s.png, s.info);
  const int type = png_get_color_type(s.png, s.info);
  if (depth == 16) png_set_strip_16(s.png);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(s.png);
  // Alpha dropped, also the one a palette's or grey's transparency (tRNS) becomes.
  if ((type & PNG_COLOR_MASK_ALPHA) != 0 || png_get_valid(s.png, s.info, PNG_INFO_tRNS) != 0)
    png_set_strip_alpha(s.png);
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  if (!imageSizeProblem(width, height).empty() ||
      png_get_rowbytes(s.png, s.info) != static_cast<png_size_t>(width) * 3) {
    png_error(s.png, "unexpected row layout");
  }
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  rows.resize(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = out.rgb.data() + std::size_t{width} * 3 * y;
  png_read_image(s.png, rows.data());
  png_read_end(s.png, nullptr);
  return true;
}

// ---- JPEG -----------------------------------------------------------------------
struct JpegState {
  jpeg_error_mgr manager;  // first: libjpeg's err pointer is this struct's
  std::jmp_buf jump;
  char error[JMSG_LENGTH_MAX] = {0};
  char corrupt[JMSG_LENGTH_MAX] = {0};  // the first warning that image data is missing
  jpeg_decompress_struct info;
};

void onJpegError(j_common_ptr info) {
  auto* s = reinterpret_cast<JpegState*>(info->err);
  (*info->err->format_message)(info, s->error);
  std::longjmp(s->jump, 1);
}

// Warnings (level -1) that mean the picture is not all there: the entropy data
// ended early (a marker or the end of the file came first), a bad Huffman code,
// lost restart markers. Others ("extraneous bytes before marker", common in
// camera JPEGs) leave the pixels whole and are ignored; nothing is printed.
void onJpegMessage(j_common_ptr info, int level) {
  if (level >= 0) return;  // trace messages
  auto* s = reinterpret_cast<JpegState*>(info->err);
  const int code = info->err->msg_code;
  const bool missing = code == JWRN_HIT_MARKER || code == JWRN_JPEG_EOF ||
                       code == JWRN_HUFF_BAD_CODE || code == JWRN_MUST_RESYNC ||
                       code == JWRN_NOT_SEQUENTIAL || code == JWRN_BOGUS_PROGRESSION;
  if (missing && s->corrupt[0] == '\0') (*info->err->format_message)(info, s->corrupt);
}

bool decodeJpegInto(JpegState& s, const std::string& bytes, RgbImage& out) {
  if (setjmp(s.jump)) return false;
  jpeg_create_decompress(&s.info);
  jpeg_mem_src(&s.info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&s.info, TRUE);
  if (!imageSizeProblem(s.info.image_width, s.info.image_height).empty()) {
    std::snprintf(s.error, sizeof s.error, "image size over the limit");
    return false;
  }
  s.info.out_color_space = JCS_RGB;  // from grey or YCbCr; CMYK is refused by libjpeg
  jpeg_start_decompress(&s.info);
  if (s.info.output_components != 3) {
    std::snprintf(s.error, sizeof s.error, "%d colour components, not 3",
                  s.info.output_components);
    return false;
  }
  out.width = static_cast<int>(s.info.output_width);
  out.height = static_cast<int>(s.info.output_height);
  out.rgb.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  while (s.info.output_scanline < s.info.output_height) {
    JSAMPROW row = out.rgb.data() + static_cast<std::size_t>(out.width) * 3 * s.info.output_scanline;
    jpeg_read_scanlines(&s.info, &row, 1);
  }
  jpeg_finish_decompress(&s.info);
  return true;
}

}  // namespace

Result<RgbImage> decodePng(const std::string& bytes, const std::string& path) {
  PngState s;
  s.bytes = &bytes;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &s, onPngError, onPngWarning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.png == nullptr || s.info == nullptr) {
    png_destroy_read_struct(&s.png, nullptr, nullptr);
    return Error{path + ": cannot decode the PNG (out of memory)"};
  }
  RgbImage out;
  std::vector<png_bytep> rows;
  const bool ok = decodePngInto(s, out, rows);
  png_destroy_read_struct(&s.png, &s.info, nullptr);
  if (!ok) {
    std::string why = s.error;
    if (s.warning[0] != '\0' && why.find(s.warning) == std::string::npos)
      why += std::string("; ") + s.warning;
    return Error{path + ": cannot decode the PNG (" + why + ")"};
  }
  return out;
}

Result<RgbImage> decodeJpeg(const std::string& bytes, const std::string& path) {
  JpegState s;
  s.info.err = jpeg_std_error(&s.manager);
  s.manager.error_exit = onJpegError;
  s.manager.emit_message = onJpegMessage;
  s.manager.output_message = [](j_common_ptr) {};
  RgbImage out;
  const bool ok = decodeJpegInto(s, bytes, out);
  jpeg_destroy_decompress(&s.info);
  if (!ok) return Error{path + ": cannot decode the JPEG (" + std::string(s.error) + ")"};
  if (s.corrupt[0] != '\0') {
    return Error{path + ": the JPEG's image data is cut short or corrupt (" +
                 std::string(s.corrupt) + ")"};
  }
  return out;
}

}  // namespace vsonar::io::internal
