#include "ncs_compensation/ros/convert/param_yaml.h"

#include <ros/ros.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {

YAML::Node xmlRpcToYaml(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue& v =
      const_cast<XmlRpc::XmlRpcValue&>(value);  // XmlRpc accessors are non-const
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(v) ? "true" : "false");
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(std::to_string(static_cast<int>(v)));
    // Round-trip formatting: a parameter must reach the core exactly as the user wrote it.
    case XmlRpc::XmlRpcValue::TypeDouble:
      return YAML::Node(formatDouble(static_cast<double>(v)));
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(v));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (int i = 0; i < v.size(); ++i) list.push_back(xmlRpcToYaml(v[i]));
      return list;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto it = v.begin(); it != v.end(); ++it) map[it->first] = xmlRpcToYaml(it->second);
      return map;
    }
    default:
      return YAML::Node();
  }
}

YamlReader paramsAsYaml(const ros::NodeHandle& nh, const std::string& name, bool required) {
  std::string key;
  if (!nh.searchParam(name, key)) key = nh.resolveName(name);
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(key, value)) {
    if (required) {
      throw ConfigError("param " + key, "(missing)",
                        "is required (load a scenario YAML there, e.g. <rosparam file=... ns=\"" +
                            name + "\"/>)");
    }
    return YamlReader(YAML::Node(YAML::NodeType::Map), "param " + key + ":");
  }
  YAML::Node node = xmlRpcToYaml(value);
  if (!node.IsMap())
    throw ConfigError("param " + key, "(not a mapping)", "must be a mapping of parameters");
  return YamlReader(node, "param " + key + ":");
}

YamlReader privateParams(const ros::NodeHandle& private_nh) {
  XmlRpc::XmlRpcValue value;
  YAML::Node node(YAML::NodeType::Map);
  if (private_nh.getParam(private_nh.getNamespace(), value)) node = xmlRpcToYaml(value);
  if (!node.IsMap()) node = YAML::Node(YAML::NodeType::Map);
  return YamlReader(node, "param " + private_nh.getNamespace() + ":");
}

}  // namespace ncs
