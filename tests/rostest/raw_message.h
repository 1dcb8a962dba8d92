/**
 * @file raw_message.h
 * @brief A test publisher's message of arbitrary bytes under the identity (type, MD5, definition)
 *        of a real message, like topic_tools::ShapeShifter: what a crafted TCPROS message is.
 */
#pragma once

#include <ros/ros.h>
#include <ros/serialization.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace ncs_test {

struct RawBytes {
  std::vector<uint8_t> data;  ///< the message body as sent (TCPROS adds the frame length)
  std::string md5, type, definition;
};

/// The serialized body of @p msg.
template <class M>
std::vector<uint8_t> bytesOf(const M& msg) {
  const uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<uint8_t> bytes(n);
  ros::serialization::OStream stream(bytes.data(), n);
  ros::serialization::serialize(stream, msg);
  return bytes;
}

/// Writes @p value as the little-endian uint32 at @p offset of @p bytes.
inline void patchU32(std::vector<uint8_t>* bytes, size_t offset, uint32_t value) {
  std::memcpy(bytes->data() + offset, &value, 4);
}

/// A publisher of raw bytes claiming to be @p M on @p topic.
template <class M>
ros::Publisher advertiseRaw(ros::NodeHandle& nh, const std::string& topic) {
  namespace mt = ros::message_traits;
  ros::AdvertiseOptions o(topic, 100, mt::MD5Sum<M>::value(), mt::DataType<M>::value(),
                          mt::Definition<M>::value());
  return nh.advertise(o);
}

template <class M>
RawBytes rawAs(std::vector<uint8_t> data) {
  namespace mt = ros::message_traits;
  return RawBytes{std::move(data), mt::MD5Sum<M>::value(), mt::DataType<M>::value(),
                  mt::Definition<M>::value()};
}

}  // namespace ncs_test

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<ncs_test::RawBytes> {
  static const char* value(const ncs_test::RawBytes& m) { return m.md5.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct DataType<ncs_test::RawBytes> {
  static const char* value(const ncs_test::RawBytes& m) { return m.type.c_str(); }
  static const char* value() { return "*"; }
};
template <>
struct Definition<ncs_test::RawBytes> {
  static const char* value(const ncs_test::RawBytes& m) { return m.definition.c_str(); }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<ncs_test::RawBytes> {
  template <class Stream>
  static void write(Stream& stream, const ncs_test::RawBytes& m) {
    if (!m.data.empty())
      std::memcpy(stream.advance(static_cast<uint32_t>(m.data.size())), m.data.data(),
                  m.data.size());
  }
  template <class Stream>
  static void read(Stream&, ncs_test::RawBytes&) {}
  static uint32_t serializedLength(const ncs_test::RawBytes& m) {
    return static_cast<uint32_t>(m.data.size());
  }
};
}  // namespace serialization
}  // namespace ros
