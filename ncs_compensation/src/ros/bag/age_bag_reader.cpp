#include "ncs_compensation/ros/bag/age_bag_reader.h"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include "ncs_compensation/ros/bag/applied_control_bag.h"

namespace ncs {
namespace {

constexpr const char* kType = "ncs_compensation/AppliedControl";
const std::string kMagic = "#ROSBAG V2.0\n";

using Fields = std::map<std::string, std::string>;

// Minimal reader of bag v2.0 records (http://wiki.ros.org/Bags/Format/2.0): rosbag's API needs the
// index at the end of the file, so it cannot say what a cut-off or unindexed file still holds.
class RecordScanner {
 public:
  explicit RecordScanner(const std::string& path) : in_(path, std::ios::binary) {
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0) size_ = static_cast<uint64_t>(info.st_size);
  }
  uint64_t size() const { return size_; }
  bool magicOk() {
    std::string magic(kMagic.size(), '\0');
    in_.seekg(0);
    return in_.read(&magic[0], static_cast<std::streamsize>(magic.size())) && magic == kMagic;
  }
  // Reads one record at the current position; false when the file ends inside it.
  bool next(Fields* header, std::string* data) {
    std::string raw;
    if (!readBlock(&raw)) return false;
    header->clear();
    for (size_t p = 0; p + 4 <= raw.size();) {
      uint32_t len = 0;
      std::memcpy(&len, raw.data() + p, 4);
      p += 4;
      if (p + len > raw.size()) return false;
      const std::string field = raw.substr(p, len);
      const size_t eq = field.find('=');
      if (eq != std::string::npos) (*header)[field.substr(0, eq)] = field.substr(eq + 1);
      p += len;
    }
    return readBlock(data);
  }
  uint64_t position() { return static_cast<uint64_t>(in_.tellg()); }

  static uint64_t number(const Fields& f, const std::string& key, size_t bytes) {
    const auto it = f.find(key);
    uint64_t v = 0;
    if (it != f.end() && it->second.size() >= bytes) std::memcpy(&v, it->second.data(), bytes);
    return v;
  }

 private:
  bool readBlock(std::string* out) {
    uint32_t len = 0;
    if (!in_.read(reinterpret_cast<char*>(&len), 4)) return false;
    if (position() + len > size_) return false;
    out->resize(len);
    return static_cast<bool>(in_.read(&(*out)[0], len));
  }
  std::ifstream in_;
  uint64_t size_ = 0;
};

struct Salvage {
  int64_t messages = 0;
  std::map<std::string, int64_t> per_topic;
  std::set<std::string> compressed;  // compression of chunks whose messages could not be counted
};

// Counts the complete messages before the cut, chunk by chunk (records inside a chunk as well).
Salvage salvage(const std::string& path) {
  Salvage s;
  std::map<uint32_t, std::string> topics;
  RecordScanner scanner(path);
  if (!scanner.magicOk()) return s;
  Fields header;
  std::string data;
  auto inner = [&](const std::string& chunk) {
    for (size_t p = 0; p + 4 <= chunk.size();) {
      uint32_t hlen = 0, dlen = 0;
      std::memcpy(&hlen, chunk.data() + p, 4);
      if (p + 8 + hlen > chunk.size()) return;
      std::memcpy(&dlen, chunk.data() + p + 4 + hlen, 4);
      if (p + 8 + hlen + dlen > chunk.size()) return;
      Fields f;
      for (size_t q = p + 4; q + 4 <= p + 4 + hlen;) {
        uint32_t len = 0;
        std::memcpy(&len, chunk.data() + q, 4);
        const std::string field = chunk.substr(q + 4, len);
        const size_t eq = field.find('=');
        if (eq != std::string::npos) f[field.substr(0, eq)] = field.substr(eq + 1);
        q += 4 + len;
      }
      const auto op = static_cast<unsigned char>(f["op"].empty() ? 0 : f["op"][0]);
      const auto conn = static_cast<uint32_t>(RecordScanner::number(f, "conn", 4));
      if (op == 0x07) topics[conn] = f["topic"];
      if (op == 0x02) ++s.messages, ++s.per_topic[topics[conn]];
      p += 8 + hlen + dlen;
    }
  };
  // A truncated chunk still holds complete messages before the cut: read what is there.
  std::ifstream raw(path, std::ios::binary);
  while (true) {
    const uint64_t start = scanner.position();
    if (scanner.next(&header, &data)) {
      if (header["op"] == std::string(1, '\x05')) {
        if (header["compression"] == "none")
          inner(data);
        else
          s.compressed.insert(header["compression"]);
      }
      continue;
    }
    // The cut is inside this record: if it is a chunk, scan its partial data.
    raw.seekg(static_cast<std::streamoff>(start));
    std::string rest((std::istreambuf_iterator<char>(raw)), std::istreambuf_iterator<char>());
    if (rest.size() > 8) {
      uint32_t hlen = 0;
      std::memcpy(&hlen, rest.data(), 4);
      if (8 + static_cast<size_t>(hlen) <= rest.size() &&
          rest.find(std::string("op=\x05", 4), 4) < 4 + static_cast<size_t>(hlen)) {
        inner(rest.substr(8 + hlen));
      }
    }
    break;
  }
  return s;
}

[[noreturn]] void throwTruncated(const std::string& path, uint64_t size, uint64_t index_pos,
                                 const std::string& why) {
  const Salvage s = salvage(path);
  std::string value = std::to_string(size) + " bytes";
  if (index_pos > size) value += ", index expected at byte " + std::to_string(index_pos);
  std::string rule = "the bag is truncated or damaged (" + why +
                     "): " + std::to_string(s.messages) +
                     " complete message(s) could be read before the damage";
  std::string topics;
  for (const auto& [t, c] : s.per_topic)
    topics += (topics.empty() ? "" : ", ") + t + ": " + std::to_string(c);
  if (!topics.empty()) rule += " (" + topics + ")";
  for (const auto& c : s.compressed) rule += "; chunks compressed with " + c + " were not counted";
  rule += "; run `rosbag reindex " + path + "` to recover them, then fit the reindexed bag";
  throw AgeInputError(AgeInputProblem::kTruncatedBag, path, value, rule);
}

std::string topicList(const std::vector<const rosbag::ConnectionInfo*>& connections) {
  std::set<std::string> seen;
  std::string list;
  for (const auto* c : connections) {
    if (seen.insert(c->topic).second)
      list += (list.empty() ? "" : ", ") + c->topic + " (" + c->datatype + ")";
  }
  return list.empty() ? "(none)" : list;
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string chooseTopic(const std::string& path, const std::string& requested,
                        const std::vector<const rosbag::ConnectionInfo*>& connections) {
  const std::string expected_md5 =
      ros::message_traits::MD5Sum<ncs_compensation::AppliedControl>::value();
  std::string topic = requested;
  if (topic.empty()) {
    std::set<std::string> typed, preferred;
    for (const auto* c : connections) {
      if (c->datatype != kType) continue;
      typed.insert(c->topic);
      // Whole name components: /ncs/uncompensated/actuator/applied must not match.
      const std::string suffix = kDefaultAppliedTopicSuffix;
      if (c->topic == suffix || endsWith(c->topic, "/" + suffix)) preferred.insert(c->topic);
    }
    const std::set<std::string>& pool = preferred.empty() ? typed : preferred;
    if (pool.empty()) {
      throw AgeInputError(AgeInputProblem::kNoTopic, path, "topics " + topicList(connections),
                          std::string("no topic of type ") + kType + " to read ages from");
    }
    if (pool.size() > 1) {
      std::string names;
      for (const auto& t : pool) names += (names.empty() ? "" : ", ") + t;
      throw AgeInputError(AgeInputProblem::kNoTopic, path, "candidate topics " + names,
                          "several topics could be meant; choose one with --topic");
    }
    topic = *pool.begin();
  }
  bool found = false;
  for (const auto* c : connections) {
    if (c->topic != topic) continue;
    found = true;
    if (c->datatype != kType) {
      throw AgeInputError(AgeInputProblem::kWrongType, path + ": topic " + topic,
                          "type " + c->datatype, std::string("must be ") + kType);
    }
    if (!readableAppliedControl(c->md5sum)) {
      throw AgeInputError(
          AgeInputProblem::kWrongType, path + ": topic " + topic, "md5 " + c->md5sum,
          std::string("was recorded with another definition of ") + kType +
              "; this build reads md5 " + expected_md5 + " (version 2) and " +
              kAppliedControlV1Md5 + " (version 1) (re-record, or fit with the matching version)");
    }
  }
  if (!found) {
    throw AgeInputError(AgeInputProblem::kNoTopic, path, "--topic " + topic,
                        "no such topic in the bag; it has: " + topicList(connections));
  }
  return topic;
}

}  // namespace

BagAges readAgeBag(const std::string& path, const std::string& topic, const KRange& k_range,
                   const ProgressCallback& progress) {
  requireReadableFile(path);
  RecordScanner scanner(path);
  if (!scanner.magicOk()) {
    throw AgeInputError(
        AgeInputProblem::kNotABag, path, "(file)",
        "is not a ROS bag: it does not start with '#ROSBAG V2.0' (CSV files must end in .csv)");
  }
  Fields header;
  std::string data;
  if (!scanner.next(&header, &data) || header["op"] != std::string(1, '\x03')) {
    throwTruncated(path, scanner.size(), 0, "no complete file header record");
  }
  const uint64_t index_pos = RecordScanner::number(header, "index_pos", 8);
  if (index_pos == 0) {
    throw AgeInputError(
        AgeInputProblem::kUnindexedBag, path, "index_pos 0",
        "the bag has no index (still being recorded, or the recorder was stopped hard); run "
        "`rosbag reindex " +
            path + "`" + (endsWith(path, ".active") ? " and rename it to .bag" : ""));
  }
  if (index_pos >= scanner.size())
    throwTruncated(path, scanner.size(), index_pos, "it ends before its index");

  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throwTruncated(path, scanner.size(), index_pos, std::string("rosbag: ") + e.what());
  }
  const std::string chosen = chooseTopic(path, topic, rosbag::View(bag).getConnections());
  rosbag::View view(bag, rosbag::TopicQuery(chosen));
  const double total = std::max<double>(1.0, view.size());

  BagAges out{AgeTally(RecordLocation{path + ": " + chosen, false}), chosen};
  out.tally.k_marks_gaps = true;
  out.tally.setKRange(k_range);
  int64_t index = 0;
  uint64_t session = 0;
  try {
    for (const rosbag::MessageInstance& m : view) {
      ++index;
      const auto msg = instantiateApplied(m);
      if (!msg) {
        throw AgeInputError(AgeInputProblem::kWrongType, out.tally.location().format(index),
                            "md5 " + m.getMD5Sum(), std::string("cannot be read as ") + kType);
      }
      if (index == 1 || msg->plant_session != session) out.tally.startSegment();
      session = msg->plant_session;
      if (msg->age == -1) {
        ++out.tally.no_packet;  // start-up: no packet applied yet; not an age
      } else if (msg->age < 0) {
        throw AgeInputError(AgeInputProblem::kNegativeAge, out.tally.location().format(index),
                            "age " + std::to_string(msg->age),
                            "ages are >= 0; only -1 (no packet yet) is allowed");
      } else {
        out.tally.add(msg->k, msg->age, index);
      }
      if (progress && index % 65536 == 0) progress(static_cast<double>(index) / total);
    }
  } catch (const rosbag::BagException& e) {
    throw AgeInputError(AgeInputProblem::kTruncatedBag, path,
                        "message #" + std::to_string(index) + " of " + chosen,
                        "reading failed after " + std::to_string(index - 1) + " message(s) (" +
                            e.what() + "); run `rosbag reindex " + path + "`");
  }
  if (progress) progress(1.0);
  return out;
}

}  // namespace ncs
