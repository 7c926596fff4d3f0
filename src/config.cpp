#include "vsonar/config.hpp"

#include <cmath>
#include <set>

namespace vsonar {

int classId(const ColorOptions& colors, const std::string& name) {
  for (std::size_t i = 0; i < colors.classes.size(); ++i) {
    if (colors.classes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int unknownClassId(const ColorOptions& colors) {
  return colors.unknown_class.empty() ? 0 : classId(colors, colors.unknown_class);
}

namespace {

Status checkDefined(const ColorOptions& colors, const std::string& key, const std::string& name) {
  if (classId(colors, name) < 0) {
    return Error{key + ": class '" + name + "' is not defined in colors.classes"};
  }
  return okStatus();
}

Status checkDefined(const ColorOptions& colors, const std::string& key,
                    const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (Status s = checkDefined(colors, key + "[" + std::to_string(i) + "]", names[i]); !s) {
      return s;
    }
  }
  return okStatus();
}

}  // namespace

Status validate(const Config& config) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(config.camera.pose.xyz[i]) || !std::isfinite(config.camera.pose.rpy[i])) {
      return Error{"camera.pose: xyz and rpy must be finite numbers"};
    }
  }

  const ColorOptions& colors = config.colors;
  std::set<std::string> names;
  std::set<std::array<std::uint8_t, 3>> rgbs;
  if (colors.classes.size() > kNoLabel) {
    return Error{"colors.classes: at most " + std::to_string(kNoLabel) + " classes, got " +
                 std::to_string(colors.classes.size())};
  }
  for (std::size_t i = 0; i < colors.classes.size(); ++i) {
    const ColorClass& c = colors.classes[i];
    const std::string key = "colors.classes[" + std::to_string(i) + "]";
    if (c.name.empty()) return Error{key + ".name: must not be empty"};
    if (!names.insert(c.name).second) {
      return Error{key + ".name: class '" + c.name + "' is defined twice"};
    }
    if (!rgbs.insert(c.display_rgb).second) {
      return Error{key + ".display_rgb: class '" + c.name +
                   "' has the same display colour as another class (label masks need unique "
                   "colours)"};
    }
    if (!(c.confidence > 0.0 && c.confidence <= 1.0)) {
      return Error{key + ".confidence: must lie in (0, 1], got " + std::to_string(c.confidence)};
    }
  }
  if (Status s = colors.training.validate(); !s) return s;
  if (!colors.unknown_class.empty()) {
    if (Status s = checkDefined(colors, "colors.unknown_class", colors.unknown_class); !s) {
      return s;
    }
  }

  const ObjectOptions& objects = config.objects;
  if (Status s = checkDefined(colors, "objects.floor_classes", objects.floor_classes); !s) return s;
  if (Status s = checkDefined(colors, "objects.ignore_classes", objects.ignore_classes); !s) {
    return s;
  }
  std::set<std::string> types;
  for (std::size_t i = 0; i < objects.types.size(); ++i) {
    const ObjectRule& rule = objects.types[i];
    const std::string key = "objects.types[" + std::to_string(i) + "]";
    if (rule.name.empty()) return Error{key + ".name: must not be empty"};
    if (!types.insert(rule.name).second) {
      return Error{key + ".name: object type '" + rule.name + "' is defined twice"};
    }
    if (Status s = checkDefined(colors, key + ".ok", rule.ok); !s) return s;
    if (Status s = checkDefined(colors, key + ".best", rule.best); !s) return s;
    bool best_is_ok = false;
    for (const std::string& ok : rule.ok) best_is_ok = best_is_ok || ok == rule.best;
    if (!best_is_ok) {
      return Error{key + ".best: class '" + rule.best + "' must also be one of the ok classes"};
    }
    if (rule.k < 0) return Error{key + ".k: must be >= 0, got " + std::to_string(rule.k)};
  }
  return okStatus();
}

}  // namespace vsonar
