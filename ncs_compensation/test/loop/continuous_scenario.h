// The paper scenario with its plant given as a continuous pair (a damped oscillator), for the
// tests of plant.continuous (docs/lab_model.md).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace ncs {

inline std::string continuousScenarioText(const std::string& extra_edit_from = "",
                                          const std::string& extra_edit_to = "") {
  std::ifstream in(NCS_CONFIG_DIR "/paper_scenario.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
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
