/**
 * @file config_error.h
 * @brief The one exception type for invalid configuration and input data.
 *
 * Every refusal names where the value came from (file and key, or parameter and namespace), the
 * offending value and the rule it breaks, so that the user can fix it without reading code.
 */
#pragma once

#include <stdexcept>
#include <string>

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

  const std::string& where() const { return where_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string where_;
  std::string value_;
  std::string rule_;
};

}  // namespace ncs
