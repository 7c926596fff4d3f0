#include "vsonar/io/tm_file.hpp"

#include <cstdio>
#include <set>
#include <sstream>

#include "vsonar/io/file_util.hpp"

namespace vsonar::io {
namespace {

constexpr const char* kMagic = "TMAP\n";
constexpr const char* kTypePrime = "YUV'8\n";
constexpr const char* kTypeSwapped = "YUV8\n";

std::string canonicalHeader(TmLayout layout) {
  return std::string(kMagic) + (layout == TmLayout::kYuvPrime ? kTypePrime : kTypeSwapped) +
         "16 64 64\n";
}

bool isPadding(char c) { return c == '\0' || c == '\n' || c == '\r' || c == ' ' || c == '\t'; }

// File offset of box (y, u, v) within the data section.
int fileOffset(TmLayout layout, int y, int u, int v) {
  return layout == TmLayout::kYuvPrime ? ColorTable::boxIndex(y, u, v)
                                       : (y * ColorTable::kVBins + v) * ColorTable::kUBins + u;
}

}  // namespace

Result<TmFile> parseTm(const std::string& bytes, const std::string& name) {
  std::size_t pos = 0;
  auto nextLine = [&](std::string& line) {
    const std::size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos || nl - pos > 64) return false;
    line = bytes.substr(pos, nl + 1 - pos);
    pos = nl + 1;
    return true;
  };
  std::string magic, type, size;
  if (!nextLine(magic) || magic != kMagic) {
    return Error{name + ": not a CMVision .tm table (the file does not start with TMAP)"};
  }
  TmFile file;
  if (!nextLine(type)) return Error{name + ": .tm header ends after TMAP"};
  if (type == kTypePrime) {
    file.layout = TmLayout::kYuvPrime;
  } else if (type == kTypeSwapped) {
    file.layout = TmLayout::kYuvSwapped;
  } else {
    type.pop_back();
    return Error{name + ": unsupported .tm type '" + type + "' (expected YUV'8 or YUV8)"};
  }
  if (!nextLine(size)) return Error{name + ": .tm header has no size line"};
  int ny = 0, n1 = 0, n2 = 0;
  char extra = 0;
  if (std::sscanf(size.c_str(), "%d %d %d %c", &ny, &n1, &n2, &extra) != 3 || ny != 16 ||
      n1 != 64 || n2 != 64) {
    size.pop_back();
    return Error{name + ": .tm size line '" + size + "' is not the supported '16 64 64'"};
  }
  file.header = bytes.substr(0, pos);
  if (file.header == canonicalHeader(file.layout)) file.header.clear();

  const std::size_t data_bytes = bytes.size() - pos;
  if (data_bytes < static_cast<std::size_t>(ColorTable::kSize)) {
    return Error{name + ": .tm is short: " + std::to_string(data_bytes) +
                 " bytes of table data, expected " + std::to_string(ColorTable::kSize)};
  }
  file.trailer = bytes.substr(pos + ColorTable::kSize);
  bool padding = file.trailer.size() <= kMaxTrailingPadding;
  for (char c : file.trailer) padding = padding && isPadding(c);
  if (!padding) {
    return Error{name + ": .tm is long: " + std::to_string(data_bytes) +
                 " bytes of table data, expected " + std::to_string(ColorTable::kSize)};
  }

  const char* data = bytes.data() + pos;
  for (int y = 0; y < ColorTable::kYBins; ++y) {
    for (int u = 0; u < ColorTable::kUBins; ++u) {
      for (int v = 0; v < ColorTable::kVBins; ++v) {
        file.table.setBox(y, u, v,
                          static_cast<std::uint8_t>(data[fileOffset(file.layout, y, u, v)]));
      }
    }
  }
  return file;
}

std::string serializeTm(const TmFile& file) {
  std::string out = file.header.empty() ? canonicalHeader(file.layout) : file.header;
  const std::size_t start = out.size();
  out.resize(start + ColorTable::kSize);
  for (int y = 0; y < ColorTable::kYBins; ++y) {
    for (int u = 0; u < ColorTable::kUBins; ++u) {
      for (int v = 0; v < ColorTable::kVBins; ++v) {
        out[start + fileOffset(file.layout, y, u, v)] = static_cast<char>(file.table.box(y, u, v));
      }
    }
  }
  return out + file.trailer;
}

Result<TmFile> readTmFile(const std::string& path) {
  Result<std::string> bytes = readFileBytes(path);
  if (!bytes) return Error{bytes.error()};
  return parseTm(*bytes, path);
}

Status writeTmFile(const std::string& path, const TmFile& file) {
  return writeFileAtomic(path, serializeTm(file));
}

Result<std::vector<ColEntry>> parseCol(const std::string& text, const std::string& name) {
  std::vector<ColEntry> entries;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    // index (r g b) "name" [merge [density]]
    ColEntry e;
    int rgb[3] = {0, 0, 0};
    char name_buf[256] = {};
    int used = 0;
    const int got = std::sscanf(line.c_str(), " %d ( %d %d %d ) \"%255[^\"]\"%n", &e.index, &rgb[0],
                                &rgb[1], &rgb[2], name_buf, &used);
    bool ok = got == 5;
    if (ok) {
      int more = 0;
      const char* rest = line.c_str() + used;
      if (std::sscanf(rest, " %d%n", &e.merge_threshold, &more) == 1) {
        rest += more;
        if (std::sscanf(rest, " %lf%n", &e.density, &more) == 1) rest += more;
      }
      while (*rest == ' ' || *rest == '\t') ++rest;
      ok = *rest == '\0' && e.index >= 0;
    }
    if (!ok) {
      return Error{name + ":" + std::to_string(line_no) +
                   ": not a .col line (expected: index (r g b) \"name\" merge density)"};
    }
    for (int i = 0; i < 3; ++i) {
      if (rgb[i] < 0 || rgb[i] > 255) {
        return Error{name + ":" + std::to_string(line_no) + ": colour component " +
                     std::to_string(rgb[i]) + " is outside 0..255"};
      }
      e.rgb[i] = static_cast<std::uint8_t>(rgb[i]);
    }
    e.name = name_buf;
    entries.push_back(e);
  }
  if (entries.empty()) return Error{name + ": .col file lists no classes"};
  return entries;
}

std::string serializeCol(const std::vector<ColEntry>& entries) {
  std::string out;
  char buf[512];
  for (const ColEntry& e : entries) {
    std::snprintf(buf, sizeof buf, "%d (%d %d %d) \"%s\" %d %.2f\n", e.index, e.rgb[0], e.rgb[1],
                  e.rgb[2], e.name.c_str(), e.merge_threshold, e.density);
    out += buf;
  }
  return out;
}

Result<std::vector<ColorClass>> readColFile(const std::string& path) {
  Result<std::string> text = readFileBytes(path);
  if (!text) return Error{text.error()};
  Result<std::vector<ColEntry>> entries = parseCol(*text, path);
  if (!entries) return Error{entries.error()};
  std::vector<ColorClass> classes;
  for (const ColEntry& e : *entries) {
    if (e.index != static_cast<int>(classes.size())) {
      return Error{path + ": class indices must run 0, 1, 2, ... in order; found " +
                   std::to_string(e.index) + " where " + std::to_string(classes.size()) +
                   " was expected"};
    }
    ColorClass c;
    c.name = e.name;
    c.display_rgb = e.rgb;
    classes.push_back(c);
  }
  return classes;
}

std::vector<ColEntry> colEntries(const std::vector<ColorClass>& classes) {
  std::vector<ColEntry> entries;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    ColEntry e;
    e.index = static_cast<int>(i);
    e.rgb = classes[i].display_rgb;
    e.name = classes[i].name;
    entries.push_back(e);
  }
  return entries;
}

Result<ColorTable> loadColorTable(const Config& config) {
  const ColorOptions& colors = config.colors;
  if (colors.table.empty()) {
    return Error{"no colour table: set colors.table in the config"};
  }
  if (colors.classes.empty()) {
    return Error{"no colour classes: define colors.classes or colors.col in the config"};
  }
  Result<TmFile> file = readTmFile(colors.table);
  if (!file) return Error{file.error()};
  const int max_id = file->table.maxClassId();
  if (max_id >= static_cast<int>(colors.classes.size())) {
    return Error{colors.table + ": table holds class id " + std::to_string(max_id) +
                 " but the config defines only " + std::to_string(colors.classes.size()) +
                 " classes (ids 0.." + std::to_string(colors.classes.size() - 1) + ")"};
  }
  return std::move(file->table);
}

}  // namespace vsonar::io
