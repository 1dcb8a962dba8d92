// runTool's ladder: every exception class ends in its code of common/exit_codes.h with its message;
// the classes no tool can be made to throw on purpose (a bug, std::bad_alloc) are thrown here.
#include <gtest/gtest.h>

#include <new>
#include <sstream>
#include <stdexcept>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/resource_bound.h"

namespace ncs {
namespace {

struct Outcome {
  int code;
  std::string err;
};

template <typename Body>
Outcome run(Body body, const ToolErrorClassifier& classify = {}) {
  std::ostringstream err;
  char name[] = "tool";
  char* argv[] = {name, nullptr};
  const int code = runTool(1, argv, "tool", "usage: tool\n", body, err, classify);
  return {code, err.str()};
}

TEST(ToolRunner, TheBodysCodeIsTheExitCode) {
  EXPECT_EQ(run([](int, char**) { return 0; }).code, kExitOk);
  const Outcome failed = run([](int, char**) { return 1; });
  EXPECT_EQ(failed.code, kExitFailure);
  EXPECT_EQ(failed.err, "");
}

TEST(ToolRunner, EachExceptionClassHasItsCodeAndMessage) {
  Outcome r = run([](int, char**) -> int { throw UsageError("--x: bad"); });
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "tool: --x: bad\nusage: tool\n");
  r = run([](int, char**) -> int { throw ConfigError("f.yaml: k", "7", "must be 1"); });
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "tool: f.yaml: k: value 7 is invalid: must be 1\n");
  r = run([](int, char**) -> int { throw IoError("/x/y.csv", "cannot be opened for reading"); });
  EXPECT_EQ(r.code, 4);
  EXPECT_EQ(r.err, "tool: /x/y.csv: cannot be opened for reading\n");
  r = run([](int, char**) -> int { throw std::logic_error("index 3 out of range"); });
  EXPECT_EQ(r.code, 5);
  EXPECT_EQ(r.err, "tool: internal error (please report): index 3 out of range\n");
  r = run([](int, char**) -> int { throw 42; });
  EXPECT_EQ(r.code, 5);
  EXPECT_EQ(r.err, "tool: internal error (please report): an exception of unknown type\n");
  r = run([](int, char**) -> int { throw std::bad_alloc(); });
  EXPECT_EQ(r.code, 7);
  EXPECT_EQ(
      r.err,
      "tool: out of memory (std::bad_alloc): the input needs more memory than this machine has\n");
}

TEST(ToolRunner, AToolsOwnClassesGoThroughItsClassifierOnly) {
  const ToolErrorClassifier solver = [](const std::exception& e, std::ostream& err) {
    if (std::string(e.what()) != "solver") return -1;
    err << "tool: solver failure\n";
    return static_cast<int>(kExitSolver);
  };
  Outcome r = run([](int, char**) -> int { throw std::runtime_error("solver"); }, solver);
  EXPECT_EQ(r.code, 6);
  EXPECT_EQ(r.err, "tool: solver failure\n");
  r = run([](int, char**) -> int { throw std::runtime_error("other"); }, solver);
  EXPECT_EQ(r.code, 5);
  r = run([](int, char**) -> int { throw ConfigError("a", "b", "c"); }, solver);
  EXPECT_EQ(r.code, 3);
}

TEST(ResourceBound, RefusesAboveTwoGibNamingValueEstimateAndBound) {
  EXPECT_NO_THROW(requireMemoryWithinBound("p", "1", kMemoryBoundBytes, "x"));
  try {
    requireMemoryWithinBound("f.yaml: steps", "1000000000", 3.0 * kMemoryBoundBytes, "rows");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "f.yaml: steps: value 1000000000 is invalid: needs an estimated 6.0 GiB of memory (rows), "
        "above the bound of 2.0 GiB");
  }
  EXPECT_EQ(formatBytes(512.0 * 1024 * 1024), "512.0 MiB");
  EXPECT_EQ(formatBytes(1e18), "9.3e+08 GiB");
}

TEST(IntegerSet, SizeIsCountedWithoutExpanding) {
  EXPECT_EQ(integerSetSize("1-3,5", "--s"), 4.0);
  EXPECT_EQ(integerSetSize("0-999999999999", "--s"), 1e12);
  EXPECT_THROW(integerSetSize("3-1", "--s"), UsageError);
}

}  // namespace
}  // namespace ncs
