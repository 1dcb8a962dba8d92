/**
 * @file yaml_reader.h
 * @brief Typed, validated reads from YAML with errors that name file, key, value and rule.
 *
 * The one way ncs reads YAML (scenarios, fit.yaml, certificates): every accessor takes the key
 * path used in error messages, e.g. "paper_scenario.yaml: plant.A".
 */
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace ncs {

/// A YAML mapping together with the location it was read from.
class YamlReader {
 public:
  /// Parses @p path; throws ConfigError naming the file when it is missing or not valid YAML.
  static YamlReader fromFile(const std::string& path);
  /// Parses YAML text; @p name stands for the file in messages.
  static YamlReader fromString(const std::string& text, const std::string& name);

  YamlReader(YAML::Node node, std::string location);

  /// "file: key.path"
  const std::string& location() const { return location_; }
  /// The file this mapping was read from (fromFile, and the children of such a reader); empty
  /// for text or a parameter server's mapping, which have no folder to resolve a relative path in.
  const std::string& file() const { return file_; }
  std::string where(const std::string& key) const;
  bool has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

  /// A required nested mapping.
  YamlReader child(const std::string& key) const;
  /// Keys of this mapping not in @p known: a typo must not be silently ignored.
  void rejectUnknownKeys(const std::vector<std::string>& known) const;

  double getDouble(const std::string& key) const;
  double getDouble(const std::string& key, double fallback) const;
  int64_t getInt(const std::string& key) const;
  int64_t getInt(const std::string& key, int64_t fallback) const;
  uint64_t getUnsigned(const std::string& key) const;
  std::string getString(const std::string& key) const;
  std::string getString(const std::string& key, const std::string& fallback) const;
  bool getBool(const std::string& key, bool fallback) const;
  /// A matrix written as a list of rows: [[a, b], [c, d]]. A scalar is accepted as 1×1.
  Eigen::MatrixXd getMatrix(const std::string& key) const;
  /// A list of numbers.
  Eigen::VectorXd getVector(const std::string& key) const;
  std::vector<int64_t> getIntList(const std::string& key) const;

 private:
  YAML::Node required(const std::string& key) const;
  YAML::Node node_;
  std::string location_;
  std::string file_;
};

/// Converts a YAML scalar to double, throwing ConfigError naming @p where (NaN/Inf rejected).
double yamlToDouble(const YAML::Node& node, const std::string& where);
/// Converts a YAML scalar to an integer, rejecting fractions (e.g. "1.5") with ConfigError.
int64_t yamlToInt(const YAML::Node& node, const std::string& where);
/// Emits a matrix as a flow-style list of rows with round-trip precision.
void emitMatrix(YAML::Emitter& out, const Eigen::MatrixXd& m);
/// Emits a vector as a flow-style list with round-trip precision.
void emitVector(YAML::Emitter& out, const Eigen::VectorXd& v);

}  // namespace ncs
