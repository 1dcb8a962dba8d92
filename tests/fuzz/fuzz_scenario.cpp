// libFuzzer harness: the scenario YAML loader (YamlReader::fromString + parseScenario) on
// arbitrary text. A refusal is a ConfigError (where, value, rule); a crash, a sanitizer report or
// any other exception escaping the loader is a finding.
#include <cstdint>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ncs::YamlReader root = ncs::YamlReader::fromString(text, "fuzz.yaml");
    ncs::parseScenario(root);
  } catch (const ncs::ConfigError&) {
  }
  return 0;
}
