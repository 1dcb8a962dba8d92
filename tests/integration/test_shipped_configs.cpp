// Every shipped config/*.yaml (found by glob, so new files are checked too) is accepted by the
// reader of the component that loads it, as that component reads it:
//   scenarios (a top-level `plant`)          loadScenario, the tools' and nodes' reader
//   certificates (a top-level `modes`)       readCertificate + checkCertificate against the paper
//                                            scenario, as check_stability --certificate
//   actuator*.yaml, controller*.yaml,        the node's private-parameter reader (unknown keys
//   run_logger*.yaml, plant*.yaml            refused) and its loop channel options
//   proxy files (delay_proxy*, proxy_*)      proxyOptionsFromParams, the delay proxy's reader,
//                                            completed from the paper scenario as the node does
//   anything else                            parsed as YAML (no reader known; printed)
#include <gtest/gtest.h>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/loop/scenario.h"
#include "ncs_compensation/ros/bag/delay_trace_bag.h"
#include "ncs_compensation/ros/loop_node/loop_node_base.h"
#include "ncs_compensation/ros/node/actuator_node.h"
#include "ncs_compensation/ros/node/delay_proxy_node.h"
#include "ncs_compensation/ros/node/run_logger_node.h"
#include "ncs_compensation/ros/transport/loop_channel.h"
#include "ncs_compensation/stability/extended_model.h"
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_plant/plant_node.h"

namespace ncs {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = NCS_SOURCE_ROOT;

std::vector<std::string> shippedConfigs() {
  std::vector<std::string> files;
  for (const char* dir : {"ncs_compensation/config", "ncs_plant/config", "launch_scripts/config",
                          "tests/rostest/config"}) {
    const fs::path path = fs::path(kRoot) / dir;
    if (!fs::is_directory(path)) continue;
    for (const auto& entry : fs::directory_iterator(path)) {
      if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

/// The proxy options as delay_proxy_node reads them. The launch files set `stream` (and, for a
/// trace model, `delay/file`) next to the file: completed here with control (the channel every
/// model can serve) and the CSV trace that sits beside the file.
void checkProxy(const std::string& path, const Scenario& paper) {
  const YamlReader file = YamlReader::fromFile(path);
  YAML::Node node = YAML::Clone(file.node());
  if (!node["stream"].IsDefined()) node["stream"] = "control";
  YAML::Node delay = node["delay"];
  if (delay.IsMap() && delay["model"].IsScalar() && delay["model"].Scalar() == "trace" &&
      !delay["file"].IsDefined()) {
    for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path())) {
      if (entry.path().extension() == ".csv") delay["file"] = entry.path().string();
    }
  }
  const EmulatorOptions options = proxyOptionsFromParams(YamlReader(node, file.location()), paper);
  if (options.delay.model == DelayModelKind::kTrace)
    EXPECT_FALSE(loadDelayTrace(options.delay).empty());
}

/// What check_stability --certificate does with it: sizes and modes against the scenario.
void checkCertificateFile(const std::string& path, const Scenario& paper) {
  const Certificate certificate = readCertificate(YamlReader::fromFile(path));
  const ExtendedModel model(paper.plant, paper.K, paper.m, Formulation::kDerived, path);
  const CertificateCheck check =
      checkCertificate(makeLmiData(model, paper.age_chain), certificate, path);
  EXPECT_EQ(check.max_eigenvalues.size(), certificate.P.size());
}

/// Which reader the file goes to; "" = none known.
std::string readerOf(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  const YamlReader r = YamlReader::fromFile(path);
  if (r.has("plant")) return "scenario";
  if (r.has("modes")) return "certificate";
  for (const char* node : {"actuator", "controller", "run_logger", "plant"}) {
    if (startsWith(name, node)) return node;
  }
  if (startsWith(name, "delay_proxy") || startsWith(name, "proxy_")) return "proxy";
  return "";
}

void checkWithReader(const std::string& path, const std::string& reader, const Scenario& paper) {
  if (reader == "scenario") {
    loadScenario(path);
  } else if (reader == "certificate") {
    checkCertificateFile(path, paper);
  } else if (reader == "actuator") {
    const YamlReader r = YamlReader::fromFile(path);
    parseActuatorOptions(r);
    parseChannelOptions(r);
  } else if (reader == "controller") {
    // controller_node's whole reading of its private parameters: the channel's and the node
    // base's diagnostics thresholds.
    const YamlReader r = YamlReader::fromFile(path);
    r.rejectUnknownKeys(withChannelKeys({"diagnostics"}));
    parseChannelOptions(r);
    parseDiagnosticThresholds(r);
  } else if (reader == "run_logger") {
    parseRunLoggerOptions(YamlReader::fromFile(path));
  } else if (reader == "plant") {
    const YamlReader r = YamlReader::fromFile(path);
    parsePlantOptions(r);
    parseChannelOptions(r);
  } else if (reader == "proxy") {
    checkProxy(path, paper);
  } else {
    YamlReader::fromFile(path);
  }
}

TEST(ShippedConfigs, EveryConfigIsAcceptedByTheComponentThatReadsIt) {
  const Scenario paper = loadScenario(kRoot + "/ncs_compensation/config/paper_scenario.yaml");
  const std::vector<std::string> files = shippedConfigs();
  ASSERT_GE(files.size(), 16u) << "the shipped configs were not found under " << kRoot;
  std::map<std::string, int> per_reader;
  for (const std::string& path : files) {
    std::string reader;
    try {
      reader = readerOf(path);
      checkWithReader(path, reader, paper);
    } catch (const ConfigError& e) {
      ADD_FAILURE() << path << " (" << (reader.empty() ? "yaml" : reader) << "): " << e.what();
    }
    ++per_reader[reader.empty() ? "yaml only" : reader];
    std::printf("%-12s %s\n", reader.empty() ? "yaml only" : reader.c_str(), path.c_str());
  }
  // Every kind the project ships was recognised (a renamed file must not fall back to YAML only).
  for (const char* kind :
       {"scenario", "certificate", "actuator", "controller", "run_logger", "plant", "proxy"}) {
    EXPECT_GE(per_reader[kind], 1) << "no " << kind << " config recognised";
  }
  EXPECT_GE(per_reader["proxy"], 10);
}

TEST(ShippedConfigs, TheReadersRefuseABrokenCopy) {
  // The check above can fail: each reader refuses a typo'd key in a copy of a shipped file.
  const Scenario paper = loadScenario(kRoot + "/ncs_compensation/config/paper_scenario.yaml");
  const fs::path dir =
      fs::temp_directory_path() / ("ncs_shipped_configs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* rel :
       {"ncs_compensation/config/paper_scenario.yaml", "ncs_compensation/config/actuator.yaml",
        "ncs_compensation/config/controller.yaml", "ncs_compensation/config/run_logger.yaml",
        "ncs_plant/config/plant.yaml", "ncs_compensation/config/delay_proxy.yaml",
        "ncs_compensation/config/paper_certificate.yaml"}) {
    const fs::path copy = dir / fs::path(rel).filename();
    fs::copy_file(fs::path(kRoot) / rel, copy, fs::copy_options::overwrite_existing);
    YAML::Node node = YAML::LoadFile(copy.string());
    if (node.IsNull()) node = YAML::Node(YAML::NodeType::Map);
    node["no_such_key"] = 1;
    std::ofstream(copy.string()) << node;
    const std::string reader = readerOf(copy.string());
    EXPECT_THROW(checkWithReader(copy.string(), reader, paper), ConfigError)
        << rel << " (" << reader << ")";
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ncs
