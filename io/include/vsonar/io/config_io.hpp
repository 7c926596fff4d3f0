// Reading and writing vsonar::Config as YAML (SPEC §3).
//
// The loader is strict: an unknown key is an error that names its path
// ("colors.training.decay_rat"), a value of the wrong type names its path and what
// was expected. Relative paths (colors.table, colors.col) are resolved against
// the folder of the file they appear in; values given with --set against the
// working directory. Defaults come from the option structs only.
#pragma once

#include <string>
#include <vector>

#include "vsonar/config.hpp"
#include "vsonar/result.hpp"

namespace vsonar::io {

// Parses YAML text. `base_dir` resolves relative paths ("" = leave as written).
// Does not run vsonar::validate().
Result<Config> parseConfig(const std::string& yaml_text, const std::string& base_dir,
                           const std::string& source_name = "config");

// Applies one override "path.to.key=VALUE" (VALUE in YAML syntax, e.g.
// camera.pose.rpy=[0,0.35,0]; sequence items by index: colors.classes.2.confidence=0.7).
Result<Config> applySet(const Config& config, const std::string& assignment,
                        const std::string& base_dir);

// The whole effective config, every key with its value (what `print-config` shows).
// parseConfig(toYaml(c)) == c.
std::string toYaml(const Config& config);

// Where loading failed: the command line (a --set) or a file (config, .col).
enum class ConfigErrorKind { kNone, kUsage, kFile };

struct LoadedConfig {
  Config config;
  std::string path;  // the config file, or "" for defaults only
};

// Everything a command does to get its config: read `path` (empty: defaults),
// apply each --set in order, read the classes of colors.col if set, validate.
// On failure `kind` says whether the file or the command line was at fault.
Result<LoadedConfig> loadConfig(const std::string& path, const std::vector<std::string>& sets,
                                ConfigErrorKind* kind = nullptr);

}  // namespace vsonar::io
