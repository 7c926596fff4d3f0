// JSON helpers for the io library's own sources (never installed).
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace vsonar::io::internal {

using Json = nlohmann::ordered_json;

// REP 117 in JSON (SPEC §1): "inf", "-inf" as strings, NaN as null.
inline Json number(double v) {
  if (std::isnan(v)) return nullptr;
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// Rounded to 0.1 mm / 1e-6 rad: enough for ranges, stable text.
inline double round6(double v) { return std::round(v * 1e6) / 1e6; }
inline double round4(double v) { return std::round(v * 1e4) / 1e4; }

}  // namespace vsonar::io::internal
