// The config loader (with fuzz/config.dict): any YAML gives a valid config or
// one error line, never an escaped exception; a valid config prints as YAML
// that loads back unchanged (docs/config.md), and one --set still applies.
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "vsonar/io/config_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const vsonar::Result<vsonar::Config> c = vsonar::io::parseConfig(text, "/nonexistent");
  if (!c) {
    vsonar::fuzz::check(!c.error().empty(), "an error says what");
    return 0;
  }
  const std::string yaml = vsonar::io::toYaml(*c);
  const vsonar::Result<vsonar::Config> back = vsonar::io::parseConfig(yaml, "/nonexistent");
  vsonar::fuzz::check(back.ok(), "print-config's output loads back");
  vsonar::fuzz::check(vsonar::io::toYaml(*back) == yaml, "and unchanged");
  (void)vsonar::io::applySet(*c, "scan.max_range_m=5", "/nonexistent");
  return 0;
}
