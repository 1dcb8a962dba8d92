// The diagnostics thresholds of the loop nodes (loop_node_base.h, actuator_node.h): defaults,
// refusals, and the `diagnostics` blocks of the shipped config YAMLs; the actuator's mode.
#include <gtest/gtest.h>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/node/actuator_node.h"

namespace ncs {
namespace {

YamlReader params(const std::string& text) {
  return YamlReader::fromString(text, "test");
}

TEST(DiagnosticThresholds, DefaultsWithoutABlock) {
  const DiagnosticThresholds t = parseDiagnosticThresholds(params("mode: compensated"));
  EXPECT_DOUBLE_EQ(t.period_s, 1.0);
  EXPECT_DOUBLE_EQ(t.drop_warn_fraction, 0.1);
  EXPECT_DOUBLE_EQ(t.drop_error_fraction, 0.5);
  EXPECT_DOUBLE_EQ(t.miss_warn_fraction, 0.0);
  EXPECT_DOUBLE_EQ(t.miss_error_fraction, 0.1);
  const ActuatorDiagnostics a = parseActuatorDiagnostics(params("mode: compensated"));
  EXPECT_DOUBLE_EQ(a.hold_error_s, 0.2);
  EXPECT_DOUBLE_EQ(a.hold_warn_fraction, 0.2);
}

TEST(DiagnosticThresholds, ReadsTheBlock) {
  const auto p = params(
      "diagnostics: {period_s: 0.5, drop_warn_fraction: 0.2, drop_error_fraction: 0.3, "
      "hold_error_s: 0.06}");
  const DiagnosticThresholds t = parseDiagnosticThresholds(p, {"hold_error_s"});
  EXPECT_DOUBLE_EQ(t.period_s, 0.5);
  EXPECT_DOUBLE_EQ(t.drop_warn_fraction, 0.2);
  EXPECT_DOUBLE_EQ(t.drop_error_fraction, 0.3);
  EXPECT_DOUBLE_EQ(parseActuatorDiagnostics(p).hold_error_s, 0.06);
}

TEST(DiagnosticThresholds, RefusesBadValuesNamingTheParameter) {
  const auto refused = [](const std::string& text, const std::vector<std::string>& node_keys = {}) {
    try {
      parseDiagnosticThresholds(params(text), node_keys);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("diagnostics: {hold_error_s: 1}").find("hold_error_s"), std::string::npos)
      << "a node key not declared by the node is unknown";
  EXPECT_EQ(refused("diagnostics: {hold_error_s: 1}", {"hold_error_s"}), "");
  EXPECT_NE(refused("diagnostics: {period_s: 0.01}").find("period_s"), std::string::npos);
  EXPECT_NE(refused("diagnostics: {drop_warn_fraction: 1.5}").find("drop_warn_fraction"),
            std::string::npos);
  EXPECT_NE(refused("diagnostics: {drop_warn_fraction: 0.6, drop_error_fraction: 0.5}")
                .find("drop_error_fraction"),
            std::string::npos)
      << "ERROR below WARN";
  EXPECT_NE(refused("diagnostics: 3").find("diagnostics"), std::string::npos);
  EXPECT_THROW(parseActuatorDiagnostics(params("diagnostics: {hold_error_s: 0}")), ConfigError);
  EXPECT_THROW(parseActuatorDiagnostics(params("diagnostics: {hold_warn_fraction: -0.1}")),
               ConfigError);
}

TEST(DiagnosticThresholds, TheShippedConfigsParse) {
  const std::string dir = NCS_CONFIG_DIR;
  for (const char* file : {"controller.yaml", "delay_proxy.yaml", "run_logger.yaml"}) {
    EXPECT_NO_THROW(parseDiagnosticThresholds(YamlReader::fromFile(dir + "/" + file))) << file;
  }
  const YamlReader actuator = YamlReader::fromFile(dir + "/actuator.yaml");
  EXPECT_NO_THROW(parseDiagnosticThresholds(actuator, {"hold_error_s", "hold_warn_fraction"}));
  EXPECT_NO_THROW(parseActuatorOptions(actuator));
  EXPECT_DOUBLE_EQ(parseActuatorDiagnostics(actuator).hold_error_s, 0.2);
  EXPECT_NO_THROW(
      parseDiagnosticThresholds(YamlReader::fromFile(dir + "/../../ncs_plant/config/plant.yaml")));
}

// The actuator's mode (config/actuator.yaml): the three names, anything else refused naming the
// rule.
TEST(ActuatorOptions, ModeNamesTheThreeModes) {
  EXPECT_EQ(parseActuatorOptions(params("mode: compensated")).mode, ActuatorMode::kCompensated);
  EXPECT_EQ(parseActuatorOptions(params("mode: uncompensated")).mode, ActuatorMode::kUncompensated);
  EXPECT_EQ(parseActuatorOptions(params("mode: consistent")).mode, ActuatorMode::kConsistent);
  EXPECT_EQ(parseActuatorOptions(params("plant_silence_periods: 5")).mode,
            ActuatorMode::kCompensated)
      << "default";
  try {
    parseActuatorOptions(params("mode: smart"));
    ADD_FAILURE() << "mode smart accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("must be compensated, uncompensated or consistent"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ncs
