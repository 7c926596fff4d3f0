// Helpers shared by the fuzz targets (fuzz/README.md): a scratch file for the
// readers that take a path, and the project's source folder for presets.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace vsonar::fuzz {

// A file of this process holding `size` bytes of `data` (rewritten each call),
// with the given extension (readers decide the format by it).
inline std::string scratchFile(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  const std::string path =
      "/tmp/vsonar_fuzz_" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();  // the harness's own failure, not a finding
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

// Fails the run (libFuzzer reports it as a crash with the input).
inline void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz property violated: %s\n", what);
    __builtin_trap();
  }
}

}  // namespace vsonar::fuzz
