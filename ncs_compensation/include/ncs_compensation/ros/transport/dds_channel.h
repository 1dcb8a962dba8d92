/**
 * @file dds_channel.h
 * @brief Cyclone DDS (C API 0.10) writer and reader of the loop's channel messages; the only
 *        header of the DDS side, and dds_channel.cpp the only file that includes <dds/dds.h>.
 *
 * Both use best-effort reliability, keep-last history of DdsOptions::history_depth samples, and
 * the domain DdsOptions::domain_id, configured by the Cyclone XML that CYCLONEDDS_URI names
 * (launch_scripts/cyclonedds/: unicast peers, no multicast). Instantiated for
 * ncs_compensation::Measurement and ncs_compensation::ControlPacket (types of idl/ncs_loop.idl).
 */
#pragma once

#include <boost/shared_ptr.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace ncs {

/// How a DdsReader hands its samples to the callback.
enum class DdsDelivery {
  kWaitset,  ///< the reader's own thread waits on a waitset and takes them (default)
  kListener  ///< Cyclone's data-available listener, in the Cyclone thread that delivers the sample
};

struct DdsOptions {
  int domain_id = 0;       ///< DDS domain, 0..230
  int history_depth = 16;  ///< keep-last depth of writer and reader, samples, 1..1000
  DdsDelivery delivery = DdsDelivery::kWaitset;  ///< reader side only
};

template <class Msg>
class DdsWriter {
 public:
  /// @throws std::runtime_error naming the topic and Cyclone's error when an entity cannot be made
  DdsWriter(const std::string& topic, const DdsOptions& options);
  ~DdsWriter();
  DdsWriter(const DdsWriter&) = delete;
  DdsWriter& operator=(const DdsWriter&) = delete;
  void write(const Msg& msg);
  uint32_t matchedReaders() const;
  uint64_t writeFailures() const { return write_failures_; }
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  int32_t participant_ = 0, writer_ = 0;
  std::atomic<uint64_t> write_failures_{0};
};

template <class Msg>
class DdsReader {
 public:
  using Callback = std::function<void(const boost::shared_ptr<const Msg>&)>;
  /// Calls @p callback once per sample received, in order of receipt: from the reader thread it
  /// starts (DdsDelivery::kWaitset) or from Cyclone's delivering thread (kListener; Cyclone's
  /// threads take their scheduling from its XML, launch_scripts/cyclonedds/).
  DdsReader(const std::string& topic, const DdsOptions& options, Callback callback);
  ~DdsReader();
  DdsReader(const DdsReader&) = delete;
  DdsReader& operator=(const DdsReader&) = delete;
  uint32_t matchedWriters() const;
  uint64_t samplesLost() const;
  const std::string& topic() const { return topic_; }

 private:
  void run();
  /// Takes every available sample and hands it to the callback.
  void takeAll();
  static void onDataAvailable(int32_t reader, void* self);

  std::string topic_;
  Callback callback_;
  int32_t participant_ = 0, reader_ = 0, waitset_ = 0, guard_ = 0;
  bool listener_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace ncs
