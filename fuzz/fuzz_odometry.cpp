// The odometry CSV reader: any bytes give samples or an error naming the line.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/io/stream_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsonar::fuzz::scratchFile(data, size, ".csv");
  const auto odo = vsonar::io::readOdometryCsv(path);
  if (!odo) vsonar::fuzz::check(odo.error().find(path) == 0, "an error names the file");
  return 0;
}
