// Strict YAML reading for the io library's own sources (never installed): a
// wrong key or value fails with its path ("scan.max_range_m: expected a
// number, got 'far'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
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

// Checks every key of the mapping `map` at `path` ("" at the top level) against
// `known`: a key must be a name (a scalar; {[1, 2]: 3} is none), given once
// (yaml-cpp keeps both of a key given twice and reads the first: a mistake),
// and one of the known keys.
inline void checkKeys(const YAML::Node& map, const std::string& path,
                      const std::set<std::string>& known) {
  auto child = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  for (const auto& kv : map) {
    if (!kv.first.IsScalar())
      fail(path.empty() ? "the top level" : path, "a key must be a name, got " + describe(kv.first));
    const std::string key = kv.first.Scalar();
    int times = 0;
    for (const auto& other : map) times += other.first.IsScalar() && other.first.Scalar() == key;
    if (times > 1) fail(child(key), "given twice");
    if (known.count(key) == 0) {
      std::string hint;
      for (const std::string& k : known) hint += (hint.empty() ? "" : ", ") + k;
      fail(child(key), "unknown key (known here: " + hint + ")");
    }
  }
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
