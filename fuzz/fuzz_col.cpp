// The CMVision .col reader: any text gives classes or an error; classes read
// back serialise to a file that reads back to as many classes.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/io/tm_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto col = vsonar::io::parseCol(text, "fuzz.col");
  if (!col) return 0;
  const auto back = vsonar::io::parseCol(vsonar::io::serializeCol(*col), "back.col");
  vsonar::fuzz::check(back.ok() && back->size() == col->size(), "a serialised .col reads back");
  return 0;
}
