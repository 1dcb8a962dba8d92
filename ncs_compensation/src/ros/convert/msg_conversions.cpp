#include "ncs_compensation/ros/convert/msg_conversions.h"

#include <random>

namespace ncs {

Eigen::VectorXd toVector(const std::vector<double>& values, int size) {
  if (static_cast<int>(values.size()) != size) return Eigen::VectorXd();
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

std::vector<double> toStd(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd measurementState(const ncs_compensation::Measurement& msg, int states, int inputs) {
  const Eigen::VectorXd x = toVector(msg.x, states);
  if (x.size() != states || !x.allFinite()) return Eigen::VectorXd();
  if (!msg.u_prev.empty()) {
    const Eigen::VectorXd u = toVector(msg.u_prev, inputs);
    if (u.size() != inputs || !u.allFinite()) return Eigen::VectorXd();
  }
  return x;
}

Eigen::VectorXd appliedInput(const ncs_compensation::AppliedControl& msg, int inputs) {
  const Eigen::VectorXd u = toVector(msg.u, inputs);
  if (u.size() != inputs || !u.allFinite()) return Eigen::VectorXd();
  return u;
}

StampVerdict checkSampleStamp(const ros::Time& stamp) {
  return checkStamp(stamp.toSec(), ros::Time::now().toSec());
}

ncs_compensation::PacketReceipt receiptMsg(const std::string& stream, uint64_t session,
                                           uint64_t sequence, int64_t source_k,
                                           const std::string& verdict) {
  ncs_compensation::PacketReceipt msg;
  msg.header.stamp = ros::Time::now();
  msg.stream = stream;
  msg.session = session;
  msg.sequence = sequence;
  msg.source_k = source_k;
  msg.t_received = msg.header.stamp;
  msg.verdict = verdict;
  return msg;
}

ControlPacket fromMsg(const ncs_compensation::ControlPacket& msg, int inputs, int horizon) {
  ControlPacket p;
  p.source_k = msg.source_k;
  p.plant_session = msg.plant_session;
  p.controller_session = msg.controller_session;
  p.sequence = msg.sequence;
  const size_t expected = static_cast<size_t>(inputs) * static_cast<size_t>(horizon + 1);
  if (static_cast<int>(msg.inputs) == inputs && static_cast<int>(msg.horizon) == horizon &&
      msg.u.size() == expected) {
    p.u = Eigen::Map<const Eigen::MatrixXd>(msg.u.data(), inputs, horizon + 1);
  }
  return p;
}

void toMsg(const ControlPacket& packet, ncs_compensation::ControlPacket* msg) {
  msg->plant_session = packet.plant_session;
  msg->controller_session = packet.controller_session;
  msg->sequence = packet.sequence;
  msg->source_k = packet.source_k;
  msg->inputs = static_cast<uint32_t>(packet.u.rows());
  msg->horizon = static_cast<uint32_t>(packet.u.cols() - 1);
  msg->u.assign(packet.u.data(), packet.u.data() + packet.u.size());  // Eigen is column-major
}

ncs_compensation::AppliedControl toMsg(const AppliedControl& applied, uint64_t plant_session,
                                       uint64_t controller_session, bool deadline_miss,
                                       const ros::Time& stamp) {
  ncs_compensation::AppliedControl msg;
  msg.header.stamp = stamp;
  msg.plant_session = plant_session;
  msg.controller_session = controller_session;
  msg.k = applied.k;
  msg.u = toStd(applied.u);
  msg.age = applied.age;
  msg.source_k = applied.source_k;
  msg.held = applied.held;
  msg.deadline_miss = deadline_miss;
  return msg;
}

ncs_compensation::Counters countersMsg(
    const std::string& node, uint64_t session,
    const std::vector<std::pair<std::string, uint64_t>>& counters) {
  ncs_compensation::Counters msg;
  msg.header.stamp = ros::Time::now();
  msg.node = node;
  msg.session = session;
  for (const auto& c : counters) {
    msg.names.push_back(c.first);
    msg.values.push_back(c.second);
  }
  return msg;
}

uint64_t newSessionId() {
  std::random_device device;
  uint64_t id = 0;
  while (id == 0) id = (static_cast<uint64_t>(device()) << 32) ^ device();
  return id;
}

}  // namespace ncs
