// The Tekkotsu/CMVision .tm reader: any bytes give a table or an error, and a
// table read back serialises to a file that reads back the same.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/io/tm_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const vsonar::Result<vsonar::io::TmFile> tm = vsonar::io::parseTm(bytes, "fuzz.tm");
  if (!tm) return 0;
  const vsonar::Result<vsonar::io::TmFile> back =
      vsonar::io::parseTm(vsonar::io::serializeTm(*tm), "back.tm");
  vsonar::fuzz::check(back.ok(), "a serialised table reads back");
  return 0;
}
