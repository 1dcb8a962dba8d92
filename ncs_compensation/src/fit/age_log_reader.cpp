#include "ncs_compensation/fit/age_log_reader.h"

#include <sys/stat.h>

#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace ncs {

int exitCodeFor(AgeInputProblem problem) {
  switch (problem) {
    case AgeInputProblem::kMissingFile:
      return kExitIo;
    case AgeInputProblem::kNotABag:
      return 10;
    case AgeInputProblem::kUnindexedBag:
      return 11;
    case AgeInputProblem::kTruncatedBag:
      return 12;
    case AgeInputProblem::kWrongType:
      return 13;
    case AgeInputProblem::kNoTopic:
      return 14;
    case AgeInputProblem::kEmpty:
      return 15;
    case AgeInputProblem::kNegativeAge:
      return 16;
    case AgeInputProblem::kBadValue:
      return 17;
    case AgeInputProblem::kMalformed:
      return 18;
    case AgeInputProblem::kStatesExcludeAges:
      return 19;
    case AgeInputProblem::kImpossibleTransition:
      return 20;
  }
  return kExitConfig;
}

void requireReadableFile(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw AgeInputError(AgeInputProblem::kMissingFile, path, "(file)",
                        "does not exist: check the path");
  }
  if (!S_ISREG(info.st_mode)) {
    throw AgeInputError(AgeInputProblem::kMissingFile, path, "(not a regular file)",
                        "must be a .csv or .bag file");
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f)
    throw AgeInputError(AgeInputProblem::kMissingFile, path, "(file)",
                        "cannot be opened for reading");
  std::fclose(f);
}

bool parseInt64(const char* begin, const char* end, int64_t* value) {
  if (begin != end && *begin == '+') ++begin;
  if (begin == end) return false;
  const auto [ptr, ec] = std::from_chars(begin, end, *value);
  return ec == std::errc() && ptr == end;
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Splits a header or data line into fields at commas.
std::vector<std::string> splitFields(const char* begin, const char* end) {
  std::vector<std::string> fields;
  const char* start = begin;
  for (const char* p = begin;; ++p) {
    if (p == end || *p == ',') {
      fields.emplace_back(start, p);
      if (p == end) break;
      start = p + 1;
    }
  }
  return fields;
}

class CsvAgeParser {
 public:
  CsvAgeParser(const std::string& path, const CsvAgeOptions& options)
      : path_(path), options_(options), tally_(RecordLocation{path, true}) {
    tally_.setKRange(options.k_range);
  }

  // One line without its end-of-line characters; @p line_number counts from 1.
  void line(const char* begin, const char* end, int64_t line_number) {
    if (end > begin && end[-1] == '\r') --end;
    if (line_number == 1) return header(begin, end);
    if (begin == end) {
      pending_blank_ = line_number;  // an error only if a data line follows
      return;
    }
    if (pending_blank_ > 0) malformed(pending_blank_, "(empty line)");
    // Anything unusual (sign, CR, bad value, field count) comes here: the careful path, with its
    // messages, after fastLine() declined.
    const char* field_begin = begin;
    int field = 0;
    const char* age_begin = nullptr;
    const char* age_end = nullptr;
    const char* k_begin = nullptr;
    const char* k_end = nullptr;
    const char* held_begin = nullptr;
    const char* held_end = nullptr;
    for (const char* p = begin;; ++p) {
      if (p == end || *p == ',') {
        if (field == age_column_) age_begin = field_begin, age_end = p;
        if (field == k_column_) k_begin = field_begin, k_end = p;
        if (field == held_column_) held_begin = field_begin, held_end = p;
        ++field;
        if (p == end) break;
        field_begin = p + 1;
      }
    }
    if (field != columns_) {
      malformed(line_number, std::to_string(field) + " fields",
                "every line must have the header's " + std::to_string(columns_) + " fields");
    }
    const int64_t age = value(age_begin, age_end, options_.column, line_number);
    const int64_t k =
        k_column_ >= 0 ? value(k_begin, k_end, options_.k_column, line_number) : line_number;
    // A run's ages.csv (docs/results_contract.md) logs the instants before the first packet as
    // age -1 with held = 1: no age was observed there. With k given, skipping them leaves a gap
    // that no transition crosses; they are counted, not fitted. A -1 anywhere else stays refused.
    if (age == -1 && held_column_ >= 0 && k_column_ >= 0 &&
        value(held_begin, held_end, "held", line_number) == 1) {
      ++tally_.no_packet;
      return;
    }
    tally_.add(k, age, line_number);
  }

  // The common data line, "123,2,0" with plain digits where needed, in one pass: this runs 10^7
  // times for a large log. False leaves the line to line(), the careful path.
  bool fastLine(const char* p, const char* end, int64_t line_number) {
    if (line_number == 1 || pending_blank_ > 0) return false;
    int64_t age = 0, k = 0;
    for (int field = 0;; ++field) {
      if (field == age_column_ || field == k_column_) {
        const char* start = p;
        int64_t v = 0;
        // Digits past the 18th are only counted (the line goes to the careful path): accumulating
        // them would overflow int64 (found by fuzz_csv under UBSan).
        for (; p < end && static_cast<unsigned>(*p - '0') < 10u; ++p) {
          if (p - start < 18) v = v * 10 + (*p - '0');
        }
        if (p == start || p - start > 18 || (p < end && *p != ',')) return false;
        if (field == age_column_) age = v;
        if (field == k_column_) k = v;
      } else {
        const void* comma = std::memchr(p, ',', static_cast<size_t>(end - p));
        p = comma ? static_cast<const char*>(comma) : end;
      }
      if (p == end) {
        if (field + 1 != columns_) return false;
        break;
      }
      ++p;
    }
    tally_.add(k_column_ >= 0 ? k : line_number, age, line_number);
    return true;
  }

  AgeTally finish() {
    if (columns_ == 0) {
      throw AgeInputError(
          AgeInputProblem::kEmpty, path_, "(empty file)",
          "a CSV needs a header line naming the columns, e.g. k,age, and data lines");
    }
    tally_.k_marks_gaps = k_column_ >= 0;
    return std::move(tally_);
  }

 private:
  void header(const char* begin, const char* end) {
    const std::vector<std::string> names = splitFields(begin, end);
    columns_ = static_cast<int>(names.size());
    std::string list;
    for (int i = 0; i < columns_; ++i) {
      if (names[i] == options_.column) age_column_ = i;
      if (names[i] == options_.k_column) k_column_ = i;
      if (names[i] == "held") held_column_ = i;
      list += (i ? ", " : "") + names[i];
    }
    if (age_column_ < 0) {
      throw AgeInputError(
          AgeInputProblem::kNoTopic, path_ + ":1", "'" + options_.column + "'",
          "no such column; the header has: " + list + " (choose one with --column)");
    }
  }

  int64_t value(const char* begin, const char* end, const std::string& column,
                int64_t line_number) {
    int64_t v = 0;
    if (!parseInt64(begin, end, &v)) {
      throw AgeInputError(AgeInputProblem::kBadValue, path_ + ":" + std::to_string(line_number),
                          column + " = '" + std::string(begin, end) + "'",
                          "must be a whole number (integer)");
    }
    return v;
  }

  [[noreturn]] void malformed(int64_t line_number, const std::string& value,
                              const std::string& rule = "blank lines are allowed only at the end") {
    throw AgeInputError(AgeInputProblem::kMalformed, path_ + ":" + std::to_string(line_number),
                        value, rule);
  }

  std::string path_;
  CsvAgeOptions options_;
  AgeTally tally_;
  int columns_ = 0, age_column_ = -1, k_column_ = -1;
  int held_column_ = -1;  // a run's ages.csv: `held` marks the instants without a packet
  int64_t pending_blank_ = 0;
};

}  // namespace

AgeTally readAgeCsv(const std::string& path, const CsvAgeOptions& options) {
  requireReadableFile(path);
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  struct stat info {};
  ::stat(path.c_str(), &info);
  const double total = static_cast<double>(info.st_size);
  CsvAgeParser parser(path, options);

  // Chunked reading keeps memory constant for any file size; a line may straddle two chunks.
  constexpr size_t kChunk = 1 << 20;
  std::vector<char> buffer(kChunk);
  std::string carry;
  int64_t line_number = 0;
  size_t done = 0, next_report = 0;
  for (;;) {
    const size_t got = std::fread(buffer.data(), 1, kChunk, file.get());
    if (got == 0) break;
    done += got;
    const char* p = buffer.data();
    const char* end = p + got;
    while (p < end) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
      if (!nl) {
        carry.append(p, end);
        break;
      }
      if (!carry.empty()) {
        carry.append(p, nl);
        parser.line(carry.data(), carry.data() + carry.size(), ++line_number);
        carry.clear();
      } else if (!parser.fastLine(p, nl, ++line_number)) {
        parser.line(p, nl, line_number);
      }
      p = nl + 1;
    }
    if (options.progress && done >= next_report) {
      options.progress(total > 0 ? static_cast<double>(done) / total : 1.0);
      next_report = done + (8u << 20);
    }
  }
  if (std::ferror(file.get())) {
    throw AgeInputError(AgeInputProblem::kMissingFile, path, "(read error)",
                        "could not be read to the end");
  }
  if (!carry.empty()) parser.line(carry.data(), carry.data() + carry.size(), ++line_number);
  if (options.progress) options.progress(1.0);
  return parser.finish();
}

}  // namespace ncs
