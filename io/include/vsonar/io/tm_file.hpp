// Tekkotsu/CMVision colour table files.
//
// `.tm` threshold map: a three-line text header, then 16*64*64 class-id bytes.
//
//   TMAP\n
//   YUV'8\n   boxes in [y][u][v] order (v fastest)            -- EasyTrain writes this
//   YUV8\n    boxes in [y][v][u] order: the U and V axes swapped (cmv_threshold.h)
//   16 64 64\n
//   <65,536 bytes>
//
// Reading keeps the header text and any trailing padding so that saving a file
// that was read gives back the same bytes. Trailing bytes are accepted only as
// padding (at most kMaxTrailingPadding NUL or whitespace bytes, as in Tekkotsu's
// ball.tm); more, or other bytes, make the file "long" and an error.
//
// `.col` class list: one line per class, `index (r g b) "name" merge density`.
#pragma once

#include <string>
#include <vector>

#include "vsonar/color_table.hpp"
#include "vsonar/config.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io {

enum class TmLayout { kYuvPrime, kYuvSwapped };  // "YUV'8" and "YUV8"

struct TmFile {
  ColorTable table;
  TmLayout layout = TmLayout::kYuvPrime;
  std::string header;   // the header as read; empty means the canonical one for `layout`
  std::string trailer;  // trailing padding as read
};

inline constexpr std::size_t kMaxTrailingPadding = 4;

// `name` is used in error messages (normally the file path).
Result<TmFile> parseTm(const std::string& bytes, const std::string& name);
std::string serializeTm(const TmFile& file);

Result<TmFile> readTmFile(const std::string& path);
// Writes whole or not at all (temp file + rename).
Status writeTmFile(const std::string& path, const TmFile& file);

// The colour table a config names (colors.table), checked against its classes:
// an error when none is set, the config has no classes, the file is unreadable,
// or the table holds a class id the config does not define.
Result<ColorTable> loadColorTable(const Config& config);

struct ColEntry {
  int index = 0;
  std::array<std::uint8_t, 3> rgb{};
  std::string name;
  int merge_threshold = 8;
  double density = 0.75;
};

Result<std::vector<ColEntry>> parseCol(const std::string& text, const std::string& name);
std::string serializeCol(const std::vector<ColEntry>& entries);
// The classes of a .col file, in index order (indices must be 0, 1, 2, ...).
Result<std::vector<ColorClass>> readColFile(const std::string& path);
// A .col for the given classes (merge 8, density 0.75 as Tekkotsu's defaults).
std::vector<ColEntry> colEntries(const std::vector<ColorClass>& classes);

}  // namespace vsonar::io
