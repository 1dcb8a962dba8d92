#include "ncs_compensation/ros/transport/loop_channel.h"

#include "ncs_compensation/common/config_error.h"

namespace ncs {

std::vector<std::string> withChannelKeys(std::vector<std::string> keys) {
  keys.push_back("transport");
  keys.push_back("dds");
  return keys;
}

const char* toString(Transport transport) {
  return transport == Transport::kDds ? "dds" : "ros";
}

ChannelOptions parseChannelOptions(const YamlReader& params) {
  ChannelOptions o;
  const std::string transport = params.getString("transport", "ros");
  if (transport == "dds") {
    o.transport = Transport::kDds;
  } else if (transport != "ros") {
    throw ConfigError(params.where("transport"), transport, "must be ros or dds");
  }
  if (!params.has("dds")) return o;
  const YamlReader d = params.child("dds");
  d.rejectUnknownKeys({"domain_id", "history_depth", "delivery"});
  const int64_t domain = d.getInt("domain_id", o.dds.domain_id);
  if (domain < 0 || domain > 230)
    throw ConfigError(d.where("domain_id"), std::to_string(domain), "must be in 0..230");
  const int64_t depth = d.getInt("history_depth", o.dds.history_depth);
  if (depth < 1 || depth > 1000) {
    throw ConfigError(d.where("history_depth"), std::to_string(depth),
                      "must be in 1..1000 samples");
  }
  const std::string delivery = d.getString("delivery", "waitset");
  if (delivery == "listener") {
    o.dds.delivery = DdsDelivery::kListener;
  } else if (delivery != "waitset") {
    throw ConfigError(d.where("delivery"), delivery, "must be waitset or listener");
  }
  o.dds.domain_id = static_cast<int>(domain);
  o.dds.history_depth = static_cast<int>(depth);
  return o;
}

YamlReader withoutChannelKeys(const YamlReader& params) {
  YAML::Node node = YAML::Clone(params.node());
  if (node.IsMap()) {
    node.remove("transport");
    node.remove("dds");
  }
  return YamlReader(node, params.location());
}

std::string ddsTopicName(const std::string& resolved_ros_topic) {
  return resolved_ros_topic.rfind('/', 0) == 0 ? "ncs" + resolved_ros_topic
                                               : "ncs/" + resolved_ros_topic;
}

}  // namespace ncs
