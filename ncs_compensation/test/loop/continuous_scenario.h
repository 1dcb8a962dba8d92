// The scenario texts the scenario tests edit: the paper scenario as shipped, one edit of it, the
// ConfigError a text raises, and the paper scenario with its plant given as a continuous pair (a
// damped oscillator) for the tests of plant.continuous (docs/lab_model.md).
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/// config/paper_scenario.yaml as text.
inline std::string paperScenarioText() {
  std::ifstream in(NCS_CONFIG_DIR "/paper_scenario.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// @p text with the first occurrence of @p from replaced by @p to (a test failure if absent).
inline std::string replacedOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

/// The ConfigError that parsing @p text (named @p name) raises; a test failure if it loads.
inline ConfigError scenarioErrorOf(const std::string& text, const std::string& name) {
  try {
    parseScenario(YamlReader::fromString(text, name));
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "scenario was accepted";
  return ConfigError("", "", "");
}

inline std::string continuousScenarioText(const std::string& extra_edit_from = "",
                                          const std::string& extra_edit_to = "") {
  std::string text = paperScenarioText();
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("paper_scenario.yaml lacks: " + from);
    text.replace(at, from.size(), to);
  };
  replace("  A: [[1.0013, 0.05], [0.05, 1.0013]]",
          "  continuous: {A: [[0.0, 1.0], [-1.0, -0.5]], B: [[0.0], [1.0]]}\n#");
  replace("  B: [[0.0013], [0.05]]", "#");
  replace("K: [[10.3, 3.38]]", "K: [[0.5, 0.5]]");
  if (!extra_edit_from.empty()) replace(extra_edit_from, extra_edit_to);
  return text;
}

}  // namespace ncs
