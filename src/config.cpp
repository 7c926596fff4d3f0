#include "vsonar/config.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace vsonar {

int classId(const ColorOptions& colors, const std::string& name) {
  for (std::size_t i = 0; i < colors.classes.size(); ++i) {
    if (colors.classes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int objectTypeId(const ObjectOptions& objects, const std::string& name) {
  for (std::size_t i = 0; i < objects.types.size(); ++i) {
    if (objects.types[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::uint32_t avoidTypeMask(const Config& config) {
  std::uint32_t mask = 0;
  for (const std::string& name : config.behavior.avoid_types) {
    const int id = objectTypeId(config.objects, name);
    if (id >= 0 && id < kMaxObjectTypes) mask |= 1u << id;  // validate() keeps them below
  }
  return mask;
}

Result<CameraIntrinsics> toIntrinsics(const CameraInfo& info) {
  const std::string key = "camera.camera_info";
  auto checkMatrix = [&](const RosMatrix& m, const std::string& name) -> Status {
    if (m.rows < 0 || m.cols < 0 ||
        static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(m.cols) != m.data.size()) {
      return Error{key + "." + name + ": rows x cols is " + std::to_string(m.rows) + "x" +
                   std::to_string(m.cols) + " but data holds " + std::to_string(m.data.size()) +
                   " values"};
    }
    return okStatus();
  };
  if (Status s = checkMatrix(info.camera_matrix, "camera_matrix"); !s) return Error{s.error()};
  if (Status s = checkMatrix(info.distortion_coefficients, "distortion_coefficients"); !s) {
    return Error{s.error()};
  }
  const RosMatrix& k = info.camera_matrix;
  if (k.rows != 3 || k.cols != 3) return Error{key + ".camera_matrix: must be 3x3"};
  if (k.data[3] != 0.0 || k.data[6] != 0.0 || k.data[7] != 0.0 || k.data[8] != 1.0) {
    return Error{key + ".camera_matrix: must be [fx s cx; 0 fy cy; 0 0 1]"};
  }
  CameraIntrinsics in;
  in.width = info.image_width;
  in.height = info.image_height;
  in.fx = k.data[0];
  in.skew = k.data[1];
  in.cx = k.data[2];
  in.fy = k.data[4];
  in.cy = k.data[5];
  in.coefficients = info.distortion_coefficients.data;
  const std::string& model = info.distortion_model;
  if (model == "none" || model.empty()) {
    in.distortion = DistortionModel::kNone;
  } else if (model == "plumb_bob") {
    in.distortion = DistortionModel::kPlumbBob;
  } else if (model == "equidistant" || model == "fisheye") {
    in.distortion = DistortionModel::kEquidistant;
  } else {
    return Error{key + ".distortion_model: '" + model +
                 "' is not supported (none, plumb_bob, equidistant)"};
  }
  Result<CameraModel> m = CameraModel::create(in);
  if (!m) return Error{key + ": " + m.error()};
  return in;
}

CameraInfo toCameraInfo(const CameraIntrinsics& k) {
  CameraInfo info;
  info.image_width = k.width;
  info.image_height = k.height;
  info.camera_matrix = {3, 3, {k.fx, k.skew, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0}};
  switch (k.distortion) {
    case DistortionModel::kNone:
      info.distortion_model = "none";
      break;
    case DistortionModel::kPlumbBob:
      info.distortion_model = "plumb_bob";
      break;
    case DistortionModel::kEquidistant:
      info.distortion_model = "equidistant";
      break;
  }
  info.distortion_coefficients = {1, static_cast<int>(k.coefficients.size()), k.coefficients};
  info.projection_matrix = {
      3, 4, {k.fx, k.skew, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0}};
  return info;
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

  if (Result<CameraIntrinsics> k = toIntrinsics(config.camera.camera_info); !k) {
    return Error{k.error()};
  }
  if (Status s = config.scan.validate(); !s) return s;
  if (Status s = config.model.validate(); !s) return s;
  if (Status s = config.behavior.validate(); !s) return s;
  for (std::size_t i = 0; i < config.behavior.avoid_types.size(); ++i) {
    if (objectTypeId(config.objects, config.behavior.avoid_types[i]) < 0) {
      return Error{"behavior.avoid_types[" + std::to_string(i) + "]: '" +
                   config.behavior.avoid_types[i] + "' is not an object type"};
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
    if (Status s = c.shades.validate(); !s) return Error{key + ": " + s.error()};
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
  if (Status s = checkDefined(colors, "objects.near_ground_classes", objects.near_ground_classes);
      !s) {
    return s;
  }
  for (const std::string& c : objects.near_ground_classes) {
    for (const std::string& f : objects.floor_classes) {
      if (c == f) {
        return Error{"objects.near_ground_classes: '" + c + "' is a floor class already"};
      }
    }
  }
  for (const std::string& c : objects.near_ground_learn) {
    if (std::find(objects.near_ground_classes.begin(), objects.near_ground_classes.end(), c) ==
        objects.near_ground_classes.end()) {
      return Error{"objects.near_ground_learn: '" + c +
                   "' is not one of objects.near_ground_classes (only ground the robot stands "
                   "on is learned)"};
    }
  }
  for (const std::string& c : objects.near_ground_learn) {
    for (const ObjectRule& r : objects.types) {
      if (r.min_across_m > 0.0 && r.best == c) {
        return Error{"objects.near_ground_learn: '" + c + "' is the best class of type '" + r.name +
                     "', whose walks across the ray (min_across_m) read the table's classes, "
                     "not the learned ones"};
      }
    }
  }
  if (!objects.near_ground_learn.empty() && objects.floor_classes.empty()) {
    return Error{
        "objects.near_ground_learn: needs a floor class (objects.floor_classes) for "
        "what it learns to become"};
  }
  if (!(objects.near_ground_m >= 0.0 && objects.near_ground_m <= 100.0)) {
    return Error{"objects.near_ground_m: must lie in [0, 100] m, got " +
                 std::to_string(objects.near_ground_m)};
  }
  if (!(objects.near_ground_share >= 0.0 && objects.near_ground_share <= 1.0)) {
    return Error{"objects.near_ground_share: must lie in [0, 1], got " +
                 std::to_string(objects.near_ground_share)};
  }
  if (!(objects.near_ground_memory_m >= 0.0 && objects.near_ground_memory_m <= 100.0)) {
    return Error{"objects.near_ground_memory_m: must lie in [0, 100] m, got " +
                 std::to_string(objects.near_ground_memory_m)};
  }
  if (!(objects.near_ground_gap_m >= 0.0 && objects.near_ground_gap_m <= 100.0)) {
    return Error{"objects.near_ground_gap_m: must lie in [0, 100] m, got " +
                 std::to_string(objects.near_ground_gap_m)};
  }
  if (objects.near_ground_floor_px < 1 || objects.near_ground_floor_px > 10000) {
    return Error{"objects.near_ground_floor_px: must lie in [1, 10000], got " +
                 std::to_string(objects.near_ground_floor_px)};
  }
  if (!objects.darker_type.empty() && objectTypeId(objects, objects.darker_type) < 0) {
    return Error{"objects.darker_type: no object type '" + objects.darker_type + "'"};
  }
  if (!(objects.darker_ratio > 0.0 && objects.darker_ratio < 1.0)) {
    return Error{"objects.darker_ratio: must lie in (0, 1), got " +
                 std::to_string(objects.darker_ratio)};
  }
  if (objects.darker_min_px < 1 || objects.darker_min_px > 10000) {
    return Error{"objects.darker_min_px: must lie in [1, 10000], got " +
                 std::to_string(objects.darker_min_px)};
  }
  if (objects.darker_ref_px < 1 || objects.darker_ref_px > kMaxDarkerRefPx) {
    return Error{"objects.darker_ref_px: must lie in [1, " + std::to_string(kMaxDarkerRefPx) +
                 "], got " + std::to_string(objects.darker_ref_px)};
  }
  if (!(objects.darker_min_width_rel >= 0.0 && objects.darker_min_width_rel <= 100.0)) {
    return Error{"objects.darker_min_width_rel: must lie in [0, 100], got " +
                 std::to_string(objects.darker_min_width_rel)};
  }
  if (!(objects.darker_max_range_m >= 0.0 && objects.darker_max_range_m <= 1000.0)) {
    return Error{"objects.darker_max_range_m: must lie in [0, 1000] m, got " +
                 std::to_string(objects.darker_max_range_m)};
  }
  if (objects.types.size() > static_cast<std::size_t>(kMaxObjectTypes)) {
    return Error{"objects.types: at most " + std::to_string(kMaxObjectTypes) +
                 " object types (sets of types are 32-bit masks), got " +
                 std::to_string(objects.types.size())};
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
    if (!(rule.min_width_m >= 0.0) || !(rule.min_best_to_floor_after >= 0.0) ||
        !(rule.min_width_rel >= 0.0) || !std::isfinite(rule.min_width_m) ||
        !std::isfinite(rule.min_width_rel) || !std::isfinite(rule.min_best_to_floor_after) ||
        !(rule.min_across_m >= 0.0) || !std::isfinite(rule.min_across_m)) {
      return Error{key +
                   ": min_width_m, min_width_rel, min_across_m and min_best_to_floor_after must "
                   "be finite and >= 0"};
    }
    if (!(rule.max_floor_after >= 0.0 && rule.max_floor_after <= 1.0)) {
      return Error{key + ".max_floor_after: must lie in [0, 1], got " +
                   std::to_string(rule.max_floor_after)};
    }
    if (rule.floor_after_px < 0) return Error{key + ".floor_after_px: must be >= 0"};
    if (rule.edge_px < 0) return Error{key + ".edge_px: must be >= 0"};
    if (rule.bridge_px < 0) return Error{key + ".bridge_px: must be >= 0"};
    if (Status s = checkDefined(colors, key + ".edge_of", rule.edge_of); !s) return s;
    if (Status s = checkDefined(colors, key + ".bridge_over", rule.bridge_over); !s) return s;
    if (rule.peek_px < 0) return Error{key + ".peek_px: must be >= 0"};
    if (!std::isfinite(rule.peek_m)) return Error{key + ".peek_m: must be finite"};
    if (!rule.unless.empty() &&
        (objectTypeId(objects, rule.unless) < 0 || rule.unless == rule.name)) {
      return Error{key + ".unless: '" + rule.unless + "' is not another object type"};
    }
    // `unless` chains must end: a cycle would recurse for ever.
    for (int u = objectTypeId(objects, rule.unless), steps = 0; u >= 0;
         u = objectTypeId(objects, objects.types[static_cast<std::size_t>(u)].unless)) {
      if (++steps > static_cast<int>(objects.types.size())) {
        return Error{key + ".unless: the chain of `unless` types from '" + rule.name +
                     "' is a cycle"};
      }
    }
    for (std::size_t j = 0; j < rule.peek_types.size(); ++j) {
      if (objectTypeId(objects, rule.peek_types[j]) < 0) {
        return Error{key + ".peek_types[" + std::to_string(j) + "]: '" + rule.peek_types[j] +
                     "' is not an object type"};
      }
    }
  }
  return okStatus();
}

Result<ColorTable> trainColorTable(const ColorExamples& examples, const ColorOptions& colors) {
  std::vector<ClassTraining> params;
  for (const ColorClass& c : colors.classes) params.push_back({c.confidence, c.shades});
  return trainColorTable(examples, params, unknownClassId(colors), colors.training);
}

}  // namespace vsonar
