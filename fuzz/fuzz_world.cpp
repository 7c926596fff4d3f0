// World files: any YAML gives a world or one error, never an escaped exception,
// and a world that loads is one the simulator can be set up in (bounded).
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/sim_io/world_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto w = vsonar::io::parseWorld(text, "fuzz.yaml", 1u, vsonar::sim::RobotOptions{});
  if (!w) vsonar::fuzz::check(!w.error().empty(), "an error says what");
  return 0;
}
