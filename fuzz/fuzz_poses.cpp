// The poses JSON-lines reader, then what run does with them: the usable poses
// and the nearest one to a few stamps.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/io/stream_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsonar::fuzz::scratchFile(data, size, ".jsonl");
  const auto poses = vsonar::io::readPosesJsonl(path);
  if (!poses) return 0;
  std::vector<std::string> skipped;
  const auto usable = vsonar::io::usablePoses(*poses, path, skipped);
  for (double t : {0.0, 0.04, 1.0, 1e9, -1.0, std::nan("")}) {
    const auto pose = vsonar::io::poseAt(usable, t, 0.02);
    if (pose) vsonar::fuzz::check(pose->matrix().allFinite(), "a usable pose is finite");
  }
  return 0;
}
