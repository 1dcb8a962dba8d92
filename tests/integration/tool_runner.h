/**
 * @file tool_runner.h
 * @brief Runs a built ncs tool as a user would (shell command, stdout+stderr captured) for the
 *        integration tests, and reads files back.
 */
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace ncs_test {

/// Exit code (−1 when the tool did not exit normally, e.g. a crash) and combined output.
struct Outcome {
  int exit_code = -1;
  std::string output;
};

/// Runs `NCS_BIN_DIR/<tool> <args>` (in @p cwd when given) and captures stdout and stderr.
inline Outcome runBinary(const std::string& tool, const std::string& args,
                         const std::string& cwd = "") {
  std::string command = std::string(NCS_BIN_DIR) + "/" + tool + " " + args + " 2>&1";
  if (!cwd.empty()) command = "cd '" + cwd + "' && " + command;
  Outcome out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out.output += buffer.data();
  const int status = pclose(pipe);
  out.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

/// The whole file, bytes as they are (empty when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace ncs_test
