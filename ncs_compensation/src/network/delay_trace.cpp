#include "ncs_compensation/network/delay_trace.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

std::string trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool parseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

}  // namespace

std::vector<TraceRecord> loadDelayTraceCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw IoError(
        path, std::string("cannot be opened for reading (delay.file): ") + std::strerror(errno));
  }
  std::vector<TraceRecord> records;
  std::string line;
  int line_number = 0;
  int delay_column = -1, lost_column = -1;
  size_t columns = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_number);
    const std::vector<std::string> fields = splitFields(text);
    if (columns == 0) {
      for (size_t c = 0; c < fields.size(); ++c) {
        if (fields[c] == "delay_s") delay_column = static_cast<int>(c);
        if (fields[c] == "lost") lost_column = static_cast<int>(c);
      }
      if (delay_column < 0) {
        throw ConfigError(where, "'" + text + "'",
                          "the header must name a 'delay_s' column (and optionally 'lost')");
      }
      columns = fields.size();
      continue;
    }
    if (fields.size() != columns) {
      throw ConfigError(where, "'" + text + "'",
                        "has " + std::to_string(fields.size()) + " fields; the header has " +
                            std::to_string(columns));
    }
    TraceRecord record;
    if (lost_column >= 0) {
      const std::string& lost = fields[static_cast<size_t>(lost_column)];
      if (lost != "0" && lost != "1") {
        throw ConfigError(where + " lost", "'" + lost + "'", "must be 0 or 1");
      }
      record.lost = lost == "1";
    }
    const std::string& delay = fields[static_cast<size_t>(delay_column)];
    double value = 0.0;
    const bool number = parseNumber(delay, &value);
    if (record.lost && (delay.empty() || (number && std::isnan(value)))) {
      record.delay_s = 0.0;  // a lost packet has no delay; the column may be left empty
    } else if (!number) {
      throw ConfigError(where + " delay_s", "'" + delay + "'", "must be a number (seconds)");
    } else if (!std::isfinite(value) || value < 0.0) {
      throw ConfigError(where + " delay_s", "'" + delay + "'", "must be finite and >= 0 (seconds)");
    } else {
      record.delay_s = value;
    }
    records.push_back(record);
  }
  if (columns == 0)
    throw ConfigError(path, "(empty file)", "needs a header line with a 'delay_s' column");
  if (records.empty())
    throw ConfigError(path, "(no records)", "a delay trace needs at least one record");
  return records;
}

void validateTrace(const std::vector<TraceRecord>& trace, const std::string& where) {
  if (trace.empty())
    throw ConfigError(where, "(no records)", "a delay trace needs at least one record");
  for (size_t i = 0; i < trace.size(); ++i) {
    const TraceRecord& r = trace[i];
    if (!r.lost && (!std::isfinite(r.delay_s) || r.delay_s < 0.0)) {
      throw ConfigError(where + "[" + std::to_string(i) + "]", formatDouble(r.delay_s),
                        "delay_s must be finite and >= 0 (seconds)");
    }
  }
}

}  // namespace ncs
