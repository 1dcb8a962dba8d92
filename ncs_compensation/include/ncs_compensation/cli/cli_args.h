/**
 * @file cli_args.h
 * @brief The one command-line parser of the ncs tools: "--name value" and "--flag".
 *
 * Unknown options, missing values and malformed numbers are usage errors (exit code 2 by the
 * tools' convention) with a message naming the option, the value and the rule.
 */
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ncs_compensation/common/exit_codes.h"

namespace ncs {

/// A usage error: the tool prints it with its usage text and exits with kExitUsage.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CliArgs {
 public:
  /**
   * @param with_value options that take a value (without the leading "--")
   * @param flags      options without a value
   * @throws UsageError for unknown options or a missing value
   */
  CliArgs(int argc, char** argv, const std::set<std::string>& with_value,
          const std::set<std::string>& flags);

  bool has(const std::string& name) const { return values_.count(name) || flags_.count(name); }
  std::string get(const std::string& name, const std::string& fallback) const;
  std::string require(const std::string& name) const;
  double getDouble(const std::string& name, double fallback) const;
  int64_t getInt(const std::string& name, int64_t fallback) const;
  /// Every value of a repeatable option, in command-line order (get() returns the last one).
  std::vector<std::string> getAll(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::map<std::string, std::vector<std::string>> all_values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

/// The number of values "1-3,5" lists (duplicates counted), without expanding it: to refuse a
/// range too large before it is allocated.
double integerSetSize(const std::string& spec, const std::string& where);

/// Parses "1-3", "0,1,2,3" or "1-3,5" into a sorted list of distinct integers.
std::vector<int64_t> parseIntegerSet(const std::string& spec, const std::string& where);

/// Option @p name as a matrix in the YAML files' text, "[[1, 0], [0, 1]]"; empty when absent.
/// @throws UsageError naming the option when the text is not a matrix
Eigen::MatrixXd matrixOption(const CliArgs& args, const std::string& name);

}  // namespace ncs
