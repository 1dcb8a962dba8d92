// CSDP on SDPs with known optima, and the isolation of its exit(), crashes, hangs and param.csdp.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/stability/csdp_solver.h"

namespace ncs {
namespace {

/// minimize y1 + y2 s.t. [[y1, 1], [1, y1]] ⪰ 0 and y2 ≥ −1 (diagonal block): optimum 1 − 1 = 0.
SdpProblem smallProblem() {
  SdpProblem p;
  p.blocks = {{2, SdpBlockKind::kMatrix}, {1, SdpBlockKind::kDiagonal}};
  p.objective = Eigen::Vector2d(1.0, 1.0);
  p.A = {{{0, 0, 0, 1.0}, {0, 1, 1, 1.0}}, {{1, 0, 0, 1.0}}};
  p.C = {{0, 0, 1, -1.0}, {1, 0, 0, -1.0}};
  return p;
}

std::string expectSolverError(const std::function<void()>& f) {
  try {
    f();
  } catch (const SolverError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SolverError";
  return "";
}

TEST(CsdpSolver, SolvesASmallSdpWithAKnownOptimum) {
  const SdpSolution s = solveSdp(smallProblem(), SdpSettings{});
  EXPECT_EQ(s.code, 0) << s.log;
  EXPECT_NEAR(s.y(0), 1.0, 1e-6);
  EXPECT_NEAR(s.y(1), -1.0, 1e-6);
  EXPECT_NEAR(s.dual_objective, 0.0, 1e-6);
  EXPECT_LE(s.primal_objective, s.dual_objective + 1e-7);
  EXPECT_NE(s.log.find("Success"), std::string::npos) << s.log;
}

TEST(CsdpSolver, AStrayParamFileInTheWorkingDirectoryHasNoEffect) {
  const SdpSolution clean = solveSdp(smallProblem(), SdpSettings{});
  const std::string dir = ::testing::TempDir() + "/ncs_stray_param";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/param.csdp") << "maxiter=0\nprintlevel=9\naxtol=banana\n garbage line\n";
  const std::string cwd = std::filesystem::current_path();
  ASSERT_EQ(::chdir(dir.c_str()), 0);
  const SdpSolution stray = solveSdp(smallProblem(), SdpSettings{});
  ASSERT_EQ(::chdir(cwd.c_str()), 0);
  EXPECT_EQ(stray.code, 0) << stray.log;
  EXPECT_EQ(stray.y, clean.y);  // same input, same parameters: bit for bit
  EXPECT_EQ(stray.log.find("unrecognized"), std::string::npos);
}

TEST(CsdpSolver, ACsdpExitBecomesAClearErrorAndTheValidatorCatchesItFirst) {
  SdpProblem p = smallProblem();
  p.A.push_back(
      {});  // a variable that appears nowhere: CSDP exit(206)s on such an "empty constraint"
  p.objective = Eigen::Vector3d(1.0, 1.0, 0.0);
  SdpSettings unchecked;
  unchecked.check_input = false;
  const std::string message = expectSolverError([&] { solveSdp(p, unchecked); });
  EXPECT_NE(message.find("exited with code 206"), std::string::npos) << message;
  EXPECT_NE(message.find("invalid problem data"), std::string::npos) << message;
  EXPECT_NE(message.find("Constraint 3 is empty"), std::string::npos) << message;
  try {
    solveSdp(p, SdpSettings{});
    FAIL() << "empty variable accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "SDP data.A[2]");
  }
}

TEST(CsdpSolver, ABadReturnCodeIsAnError) {
  SdpSettings settings;
  settings.max_iterations = 1;  // cannot converge in one step
  const std::string message = expectSolverError([&] { solveSdp(smallProblem(), settings); });
  EXPECT_NE(message.find("CSDP returned code 4 (maximum iterations reached)"), std::string::npos)
      << message;
}

TEST(IsolatedCall, ChildFailuresBecomeClearErrorsAndTheDirectoryIsRemoved) {
  const std::string tmp = ::testing::TempDir() + "/ncs_isolated_tmp";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  setenv("TMPDIR", tmp.c_str(), 1);
  IsolatedOptions options;
  options.timeout_s = 1.0;
  options.explain_exit = [](int code) { return code == 42 ? "the answer" : ""; };

  std::string seen_dir;
  const IsolatedOutcome ok = runIsolated(
      "ok",
      [&](const std::string& dir) {
        std::printf("hello from the child\n");
        return dir;
      },
      options);
  EXPECT_EQ(ok.payload.rfind(tmp + "/ncs_solver_", 0), 0u) << ok.payload;
  EXPECT_NE(ok.log.find("hello from the child"), std::string::npos);

  std::string m = expectSolverError([&] {
    runIsolated(
        "exiting",
        [](const std::string&) -> std::string {
          std::printf("about to exit\n");
          std::exit(42);
        },
        options);
  });
  EXPECT_NE(m.find("exiting: the solver process exited with code 42 (the answer)"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("about to exit"), std::string::npos) << m;

  m = expectSolverError([&] {
    runIsolated(
        "crashing",
        [](const std::string&) -> std::string {
          // The default action, so the child dies of the signal also under AddressSanitizer, whose
          // SIGSEGV handler would otherwise report the deliberate crash and exit with code 1.
          ::signal(SIGSEGV, SIG_DFL);
          ::raise(SIGSEGV);
          return "";
        },
        options);
  });
  EXPECT_NE(m.find("killed by signal 11"), std::string::npos) << m;

  m = expectSolverError([&] {
    runIsolated(
        "hanging",
        [](const std::string&) -> std::string {
          ::sleep(30);
          return "";
        },
        options);
  });
  EXPECT_NE(m.find("no result within the time limit"), std::string::npos) << m;

  m = expectSolverError([&] {
    runIsolated(
        "throwing", [](const std::string&) -> std::string { throw std::runtime_error("boom"); },
        options);
  });
  EXPECT_NE(m.find("code 122 (the work threw an exception)"), std::string::npos) << m;
  EXPECT_NE(m.find("boom"), std::string::npos) << m;

  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "temporary directories left behind in " << tmp;
  if (old)
    setenv("TMPDIR", saved.c_str(), 1);
  else
    unsetenv("TMPDIR");
}

TEST(CsdpVersion, IsTheInstalledPackagesUpstreamVersion) {
  FILE* pipe = popen("dpkg-query -W -f='${Version}' libsdp-dev", "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[128] = {};
  const size_t read = std::fread(buffer, 1, sizeof buffer - 1, pipe);
  ASSERT_EQ(pclose(pipe), 0) << "dpkg-query failed";
  std::string version(buffer, read);  // [epoch:]upstream[-revision], e.g. 6.2.0-4+b1
  if (version.find(':') != std::string::npos) version.erase(0, version.find(':') + 1);
  version = version.substr(0, version.find('-'));
  ASSERT_FALSE(version.empty());
  EXPECT_EQ(csdpVersion(), version);
}

}  // namespace
}  // namespace ncs
