// Strict YAML reading for the io library's own sources (never installed): a
// wrong key or value fails with its path ("scan.max_range_m: expected a
// number, got 'far'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>

namespace vsonar::io::internal {

struct YamlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

[[noreturn]] inline void fail(const std::string& path, const std::string& what) {
  throw YamlError(path + ": " + what);
}

template <class T>
T scalarAs(const YAML::Node& node, const std::string& path, const char* expected) {
  if (!node.IsScalar()) fail(path, std::string("expected ") + expected + ", got " + describe(node));
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(path, std::string("expected ") + expected + ", got " + describe(node));
  }
}

}  // namespace vsonar::io::internal
