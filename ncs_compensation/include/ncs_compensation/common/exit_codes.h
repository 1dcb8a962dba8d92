/**
 * @file exit_codes.h
 * @brief The one table of exit codes of every ncs tool and node (docs/testing.md "Exit codes").
 *
 * runTool() (cli/tool_runner.h) and runNode() (ros/runtime/node_runner.h) map the exception
 * classes onto these codes; a tool returns kExitOk or kExitFailure itself.
 */
#pragma once

namespace ncs {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,      ///< the tool ran and the answer is negative (test failed, not stable)
  kExitUsage = 2,        ///< bad command line (UsageError)
  kExitConfig = 3,       ///< bad configuration or input content (ConfigError)
  kExitIo = 4,           ///< a file cannot be opened, read, written or created (IoError)
  kExitInternal = 5,     ///< anything unexpected: a bug, "internal error (please report)"
  kExitSolver = 6,       ///< check_stability: CSDP did not deliver a usable result (SolverError)
  kExitOutOfMemory = 7,  ///< std::bad_alloc: the machine's memory did not suffice
  // fit_delay_chain's classes of bad input (AgeInputProblem) use 10..20 (fit/age_log_reader.h).
  kExitFitInputFirst = 10,
  kExitFitInputLast = 20,
  kExitFitFailed = 21,  ///< fit_delay_chain: Ceres did not converge or the data do not identify P
};

}  // namespace ncs
