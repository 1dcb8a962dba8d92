/**
 * @file config_error.h
 * @brief The exception types for invalid configuration and input data (ConfigError, exit 3) and
 *        for files that cannot be opened, read or written (IoError, exit 4).
 *
 * Every refusal names where the value came from (file and key, or parameter and namespace), the
 * offending value and the rule it breaks, so that the user can fix it without reading code.
 */
#pragma once

#include <stdexcept>
#include <string>

#include "ncs_compensation/common/exit_codes.h"

namespace ncs {

/// Thrown for any invalid configuration value or input record.
class ConfigError : public std::runtime_error {
 public:
  /**
   * @param where  file and key (e.g. "paper_scenario.yaml: plant.A") or "param /ns/name"
   * @param value  the offending value as the user wrote it (or a short description)
   * @param rule   the rule that was broken, phrased as what is required
   */
  ConfigError(const std::string& where, const std::string& value, const std::string& rule)
      : std::runtime_error(where + ": value " + value + " is invalid: " + rule),
        where_(where),
        value_(value),
        rule_(rule) {}

  virtual ~ConfigError() = default;
  /// The tool's exit code for this refusal (kExitConfig; finer classes override it).
  virtual int exitCode() const { return kExitConfig; }

  const std::string& where() const { return where_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string where_;
  std::string value_;
  std::string rule_;
};

/// Thrown where a file cannot be opened, read, written or created: what is wrong is the file
/// system (path, permissions, space), not the file's content (that is a ConfigError).
class IoError : public std::runtime_error {
 public:
  /**
   * @param path    the file or directory
   * @param problem what failed, e.g. "cannot be opened for reading: No such file or directory"
   */
  IoError(const std::string& path, const std::string& problem)
      : std::runtime_error(path + ": " + problem), path_(path) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ncs
