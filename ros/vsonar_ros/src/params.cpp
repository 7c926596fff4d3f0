#include "vsonar_ros/params.hpp"

#include "vsonar_ros/conversions.hpp"

namespace vsonar_ros {

namespace {

const char* const kConfigSections[] = {"camera", "colors", "objects", "scan", "model", "behavior"};

vsonar::Status flatten(const std::string& path, const XmlRpc::XmlRpcValue& value,
                       std::vector<std::string>& sets) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    XmlRpc::XmlRpcValue v = value;  // the iterators are not const
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (vsonar::Status s = flatten(path + "." + it->first, it->second, sets); !s) return s;
    }
    return vsonar::okStatus();
  }
  vsonar::Result<std::string> yaml = yamlOfParam(value);
  if (!yaml) return vsonar::Error{"parameter ~" + path + ": " + yaml.error()};
  sets.push_back(path + "=" + *yaml);
  return vsonar::okStatus();
}

}  // namespace

vsonar::Status readConfigParams(const ros::NodeHandle& pnh, std::string& path,
                                std::vector<std::string>& sets) {
  pnh.param("config", path, std::string());
  for (const char* section : kConfigSections) {
    XmlRpc::XmlRpcValue value;
    if (!pnh.getParam(section, value)) continue;
    if (vsonar::Status s = flatten(section, value, sets); !s) return s;
  }
  return vsonar::okStatus();
}

}  // namespace vsonar_ros
