/**
 * @file param_yaml.h
 * @brief ROS parameters read through the core's YAML validation (the *_rosparam adapter).
 *
 * A node's parameters are fetched once from the parameter server as XmlRpc and converted to YAML,
 * so the same parser (and the same error messages: parameter, namespace, value, rule) serves
 * config files and ROS parameters.
 */
#pragma once

#include <ros/node_handle.h>

#include <string>

#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

/// Converts an XmlRpc value (as returned by NodeHandle::getParam) to YAML.
YAML::Node xmlRpcToYaml(const XmlRpc::XmlRpcValue& value);

/**
 * @brief The mapping under parameter @p name, resolved (and searched upwards) from @p nh.
 * @return a reader whose errors read "param /ns/name: key ..."; an empty mapping when absent
 *         and @p required is false.
 * @throws ConfigError when required and absent, or when it is not a mapping.
 */
YamlReader paramsAsYaml(const ros::NodeHandle& nh, const std::string& name, bool required);

/// All private parameters of the node (~), as a reader located at "param <node name>".
YamlReader privateParams(const ros::NodeHandle& private_nh);

}  // namespace ncs
