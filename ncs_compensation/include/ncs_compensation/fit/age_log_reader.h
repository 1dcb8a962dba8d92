/**
 * @file age_log_reader.h
 * @brief Reading logged ages r_k (eq. 6) for the delay-chain fit, and the classes of bad input.
 *
 * Every refusal is an AgeInputError: a ConfigError (where, value, rule) with a problem class that
 * maps to a distinct exit code of fit_delay_chain (docs/fit.md).
 */
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/fit/markov_fit.h"

namespace ncs {

/// Classes of bad input; each has its own exit code (exitCodeFor(), within kExitFitInputFirst..
/// kExitFitInputLast of common/exit_codes.h, except kMissingFile: kExitIo).
enum class AgeInputProblem {
  kMissingFile,           ///< 4: input file does not exist or cannot be read
  kNotABag,               ///< 10: a .bag that does not start with "#ROSBAG V2.0"
  kUnindexedBag,          ///< 11: index missing (.bag.active, recorder killed): rosbag reindex
  kTruncatedBag,          ///< 12: file ends before its index / inside a record
  kWrongType,             ///< 13: topic is not ncs_compensation/AppliedControl, or md5 differs
  kNoTopic,               ///< 14: no matching topic (or CSV column), or several candidates
  kEmpty,                 ///< 15: no sample or no transition to fit
  kNegativeAge,           ///< 16: age < 0 (bags: other than -1 "no packet yet")
  kBadValue,              ///< 17: not an integer, NaN, out of range
  kMalformed,             ///< 18: malformed CSV line (field count), k not increasing
  kStatesExcludeAges,     ///< 19: an observed age below the top state is not in --states
  kImpossibleTransition,  ///< 20: an observed pair the --structure forbids
};

int exitCodeFor(AgeInputProblem problem);

class AgeInputError : public ConfigError {
 public:
  AgeInputError(AgeInputProblem problem, const std::string& where, const std::string& value,
                const std::string& rule)
      : ConfigError(where, value, rule), problem_(problem) {}
  AgeInputProblem problem() const { return problem_; }
  int exitCode() const override { return exitCodeFor(problem_); }

 private:
  AgeInputProblem problem_;
};

/// Called with the fraction done in [0, 1] while reading (for a progress bar); may be empty.
using ProgressCallback = std::function<void(double fraction)>;

struct CsvAgeOptions {
  std::string column = "age";  ///< column holding the age
  std::string k_column = "k";  ///< optional: sample index; gaps where it jumps by more than 1
  KRange k_range;              ///< samples to fit (by k, or by record number without a k column)
  ProgressCallback progress;
};

/**
 * @brief Streams a CSV with a header line into an AgeTally (constant memory).
 *
 * Values must be integers (no "1.5", "nan", empty); every line must have the header's field count;
 * without a k column consecutive lines are consecutive samples. A trailing newline is optional,
 * "\r\n" line ends are accepted. Errors name "file:line".
 */
AgeTally readAgeCsv(const std::string& path, const CsvAgeOptions& options);

/// Throws kMissingFile unless @p path is a readable regular file.
void requireReadableFile(const std::string& path);

/// Parses a whole decimal integer; false for anything else (sign allowed, no spaces, no fraction).
bool parseInt64(const char* begin, const char* end, int64_t* value);

}  // namespace ncs
