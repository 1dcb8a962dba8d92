/**
 * @file serialized_layout.h
 * @brief Checks that serialized ROS message bytes have exactly the layout of the message type
 *        before roscpp deserializes them (docs/testing.md "Reliability", finding F1).
 *
 * roscpp's vector deserializer resizes the vector to the uint32 length prefix before it checks
 * that the bytes are there: a ~92-byte ControlPacket declaring 2^32 doubles makes the subscriber
 * allocate 32 GiB. serializedLayoutFits() walks the bytes field by field, in the order of the
 * generated serializer (it is driven by the message's own `allInOne` serializer, so it follows
 * every message type), without allocating: every length prefix (strings, arrays) must fit in the
 * bytes left, and the message must end exactly at the last byte. Bytes that pass deserialize
 * without a StreamOverrunException and with every array no larger than the message.
 */
#pragma once

#include <ros/serialization.h>

#include <boost/array.hpp>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace ncs {

/// A ros::serialization stream that only walks the layout (a field's value is never stored).
class LayoutCheckStream {
 public:
  LayoutCheckStream(const uint8_t* data, uint32_t size) : data_(data), left_(size) {}

  /// Called by the generated serializers for each field.
  template <class T>
  void next(T& value) {
    if (ok_) read(value);
  }
  /// The layout fitted so far (no length prefix beyond the end).
  bool ok() const { return ok_; }
  uint32_t left() const { return left_; }

 private:
  void skip(uint64_t bytes) {
    if (bytes > left_) {
      ok_ = false;
      left_ = 0;
      return;
    }
    data_ += bytes;
    left_ -= static_cast<uint32_t>(bytes);
  }
  uint32_t length() {
    if (left_ < 4) {
      ok_ = false;
      left_ = 0;
      return 0;
    }
    uint32_t n;
    std::memcpy(&n, data_, 4);  // little endian, as roscpp reads it
    skip(4);
    return n;
  }
  template <class T>
  std::enable_if_t<std::is_arithmetic<T>::value> read(T&) {
    skip(sizeof(T));
  }
  void read(std::string&) { skip(length()); }
  template <class T, class A>
  void read(std::vector<T, A>&) {
    const uint64_t n = length();
    if constexpr (std::is_arithmetic<T>::value) {
      skip(n * sizeof(T));  // 64-bit product: 2^32 doubles cannot wrap around
    } else {
      // Every element takes at least one byte in the message types of this project.
      if (n > left_) {
        ok_ = false;
        left_ = 0;
        return;
      }
      T element;
      for (uint64_t i = 0; i < n && ok_; ++i) next(element);
    }
  }
  template <class T, size_t N>
  void read(boost::array<T, N>& values) {
    for (T& v : values) next(v);
  }
  /// Messages, ros::Time, ros::Duration: their own serializer calls next() on each field.
  template <class T>
  std::enable_if_t<!std::is_arithmetic<T>::value> read(T& value) {
    ros::serialization::Serializer<T>::read(*this, value);
  }

  const uint8_t* data_;
  uint32_t left_;
  bool ok_ = true;
};

/**
 * @brief True when @p size bytes at @p data are exactly one serialized @p Msg: every length
 *        prefix fits in the bytes left and no byte is left over.
 */
template <class Msg>
bool serializedLayoutFits(const uint8_t* data, uint32_t size) {
  LayoutCheckStream stream(data, size);
  Msg scratch;  // never filled: the stream only walks the layout
  ros::serialization::Serializer<Msg>::read(stream, scratch);
  return stream.ok() && stream.left() == 0;
}

}  // namespace ncs
