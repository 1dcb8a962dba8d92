#include "ncs_compensation/ros/bag/applied_control_bag.h"

namespace ncs {

ncs_compensation::AppliedControl upgrade(const AppliedControlV1& v1) {
  ncs_compensation::AppliedControl m;
  m.header = v1.header;
  m.plant_session = v1.plant_session;
  m.controller_session = v1.controller_session;
  m.k = v1.k;
  m.u = v1.u;
  m.age = v1.age;
  m.source_k = v1.source_k;
  m.held = v1.held;
  m.deadline_miss = v1.deadline_miss;
  m.clipped = v1.clipped;
  m.safe_state = v1.safe_state;
  m.fallback = v1.safe_state ? ncs_compensation::AppliedControl::FALLBACK_SAFE_COMMAND
                             : ncs_compensation::AppliedControl::FALLBACK_NONE;
  return m;
}

bool readableAppliedControl(const std::string& md5) {
  return md5 == ros::message_traits::MD5Sum<ncs_compensation::AppliedControl>::value() ||
         md5 == kAppliedControlV1Md5;
}

boost::shared_ptr<const ncs_compensation::AppliedControl> instantiateApplied(
    const rosbag::MessageInstance& m) {
  if (m.getMD5Sum() == kAppliedControlV1Md5) {
    const auto v1 = m.instantiate<AppliedControlV1>();
    if (!v1) return nullptr;
    return boost::make_shared<const ncs_compensation::AppliedControl>(upgrade(*v1));
  }
  return m.instantiate<ncs_compensation::AppliedControl>();
}

}  // namespace ncs
