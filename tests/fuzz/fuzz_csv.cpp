// libFuzzer harness: the CSV readers of the fit (readAgeCsv) and the delay trace
// (loadDelayTraceCsv + validateTrace) on arbitrary file contents. A refusal is a ConfigError
// naming file:line; anything else (crash, other exception, sanitizer report) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/fit/age_log_reader.h"
#include "ncs_compensation/network/delay_trace.h"

namespace {
std::string tempPath() {
  static const std::string path = "/tmp/ncs_fuzz_csv_" + std::to_string(getpid()) + ".csv";
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path = tempPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) abort();
  // The first byte chooses the reader, the rest is the file.
  if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) abort();
  std::fclose(f);
  try {
    if (data[0] & 1) {
      const auto trace = ncs::loadDelayTraceCsv(path);
      ncs::validateTrace(trace, path);
    } else {
      ncs::CsvAgeOptions options;
      ncs::readAgeCsv(path, options);
    }
  } catch (const ncs::ConfigError&) {
    // refused with a message: the required behaviour
  }
  return 0;
}
