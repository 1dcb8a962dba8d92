#include "ncs_compensation/common/yaml_reader.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "(empty)";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

}  // namespace

double yamlToDouble(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw ConfigError(where, describe(node), "must be a number");
  const std::string& text = node.Scalar();
  std::string lower;
  for (char ch : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == ".nan" || lower == ".inf" || lower == "-.inf" || lower == "+.inf") {
    throw ConfigError(where, "'" + text + "'", "must be finite");
  }
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') {
    throw ConfigError(where, "'" + text + "'", "must be a number");
  }
  if (!std::isfinite(value)) throw ConfigError(where, "'" + text + "'", "must be finite");
  return value;
}

int64_t yamlToInt(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) throw ConfigError(where, describe(node), "must be an integer");
  const std::string& text = node.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE) {
    throw ConfigError(where, "'" + text + "'", "must be an integer");
  }
  return value;
}

YamlReader YamlReader::fromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw IoError(path, std::string("cannot be opened for reading: ") + std::strerror(errno));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  YamlReader reader = fromString(buffer.str(), path);
  reader.file_ = path;
  return reader;
}

YamlReader YamlReader::fromString(const std::string& text, const std::string& name) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "(file)", std::string("is not valid YAML: ") + e.what());
  }
  if (!node.IsMap()) throw ConfigError(name, describe(node), "the top level must be a mapping");
  return YamlReader(node, name + ":");
}

YamlReader::YamlReader(YAML::Node node, std::string location)
    : node_(std::move(node)), location_(std::move(location)) {}

std::string YamlReader::where(const std::string& key) const {
  if (!location_.empty() && location_.back() == ':') return location_ + " " + key;
  return location_ + "." + key;
}

bool YamlReader::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlReader::required(const std::string& key) const {
  if (!has(key)) throw ConfigError(where(key), "(missing)", "is required");
  return node_[key];
}

YamlReader YamlReader::child(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsMap()) throw ConfigError(where(key), describe(n), "must be a mapping");
  YamlReader c(n, where(key));
  c.file_ = file_;
  return c;
}

void YamlReader::rejectUnknownKeys(const std::vector<std::string>& known) const {
  const std::set<std::string> allowed(known.begin(), known.end());
  for (const auto& entry : node_) {
    // A complex key ("? [a, b]") has no string form: refuse it rather than let yaml-cpp throw
    // an exception without a location (found by fuzz_scenario).
    if (!entry.first.IsScalar())
      throw ConfigError(location_, describe(entry.first), "keys must be plain names");
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError(where(key), "(key)", "is not a known key; known keys here: " + list);
    }
  }
}

double YamlReader::getDouble(const std::string& key) const {
  return yamlToDouble(required(key), where(key));
}
double YamlReader::getDouble(const std::string& key, double fallback) const {
  return has(key) ? getDouble(key) : fallback;
}
int64_t YamlReader::getInt(const std::string& key) const {
  return yamlToInt(required(key), where(key));
}
int64_t YamlReader::getInt(const std::string& key, int64_t fallback) const {
  return has(key) ? getInt(key) : fallback;
}
uint64_t YamlReader::getUnsigned(const std::string& key) const {
  const int64_t v = getInt(key);
  if (v < 0) throw ConfigError(where(key), std::to_string(v), "must be >= 0");
  return static_cast<uint64_t>(v);
}
std::string YamlReader::getString(const std::string& key) const {
  YAML::Node n = required(key);
  if (!n.IsScalar()) throw ConfigError(where(key), describe(n), "must be a string");
  return n.Scalar();
}
std::string YamlReader::getString(const std::string& key, const std::string& fallback) const {
  return has(key) ? getString(key) : fallback;
}
bool YamlReader::getBool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const std::string text = getString(key);
  if (text == "true") return true;
  if (text == "false") return false;
  throw ConfigError(where(key), "'" + text + "'", "must be true or false");
}

Eigen::MatrixXd YamlReader::getMatrix(const std::string& key) const {
  YAML::Node n = required(key);
  const std::string at = where(key);
  if (n.IsScalar()) return Eigen::MatrixXd::Constant(1, 1, yamlToDouble(n, at));
  if (!n.IsSequence() || n.size() == 0) {
    throw ConfigError(at, describe(n), "must be a non-empty list of rows, e.g. [[1, 0], [0, 1]]");
  }
  const size_t rows = n.size();
  size_t cols = 0;
  Eigen::MatrixXd m;
  for (size_t i = 0; i < rows; ++i) {
    const YAML::Node row = n[i];
    if (!row.IsSequence() || row.size() == 0) {
      throw ConfigError(at + "[" + std::to_string(i) + "]", describe(row),
                        "each row must be a non-empty list of numbers, e.g. [[1, 0], [0, 1]]");
    }
    if (i == 0) {
      cols = row.size();
      m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    } else if (row.size() != cols) {
      throw ConfigError(at + "[" + std::to_string(i) + "]", describe(row),
                        "has " + std::to_string(row.size()) + " entries; every row must have " +
                            std::to_string(cols) + " like row 0");
    }
    for (size_t j = 0; j < cols; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          yamlToDouble(row[j], at + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
    }
  }
  return m;
}

Eigen::VectorXd YamlReader::getVector(const std::string& key) const {
  YAML::Node n = required(key);
  const std::string at = where(key);
  if (n.IsScalar()) return Eigen::VectorXd::Constant(1, yamlToDouble(n, at));
  if (!n.IsSequence() || n.size() == 0)
    throw ConfigError(at, describe(n), "must be a non-empty list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  for (size_t i = 0; i < n.size(); ++i) {
    v(static_cast<Eigen::Index>(i)) = yamlToDouble(n[i], at + "[" + std::to_string(i) + "]");
  }
  return v;
}

std::vector<int64_t> YamlReader::getIntList(const std::string& key) const {
  YAML::Node n = required(key);
  const std::string at = where(key);
  if (!n.IsSequence() || n.size() == 0)
    throw ConfigError(at, describe(n), "must be a non-empty list of integers");
  std::vector<int64_t> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(yamlToInt(n[i], at + "[" + std::to_string(i) + "]"));
  return out;
}

void emitVector(YAML::Emitter& out, const Eigen::VectorXd& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << YAML::Value << formatDouble(v(i));
  out << YAML::EndSeq;
}

void emitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& m) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < m.rows(); ++i) emitVector(out, m.row(i).transpose());
  out << YAML::EndSeq;
}

}  // namespace ncs
