/**
 * @file isolated_call.h
 * @brief Runs a piece of work in a forked child process, so that a library that calls exit(),
 *        crashes, hangs or reads files from the working directory cannot take the caller with it.
 *
 * Used for CSDP (docs/stability.md): CSDP calls exit() on bad input or when storage
 * runs out, prints to stdout and reads `param.csdp` from the working directory. The child first
 * chdir()s into a fresh temporary directory (so no stray `param.csdp` of the user is read),
 * sends its stdout and stderr to `solver.log` there, and returns its result through a pipe. Every
 * way the child can fail becomes a SolverError with the log's tail; the directory is removed.
 */
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace ncs {

/// A solver run that produced no usable result (child failure, timeout, solver return code).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct IsolatedOptions {
  double timeout_s = 300.0;  ///< wall-clock limit; the child is killed (SIGKILL) after it
  /// Optional meaning of a child's exit code (e.g. CSDP's 205 = out of memory); "" if unknown.
  std::function<std::string(int)> explain_exit;
};

/// Exit codes the child itself uses (anything else came from the work, e.g. CSDP's exit()).
constexpr int kChildSetupFailed = 121;  ///< chdir or log redirection failed
constexpr int kChildThrew = 122;        ///< the work threw; the message is in the log

struct IsolatedOutcome {
  std::string payload;   ///< what the work returned
  std::string log;       ///< everything the child printed
  double seconds = 0.0;  ///< wall time including fork and clean-up
};

/**
 * @brief Runs @p work in a child inside a fresh temporary directory (under $TMPDIR or /tmp).
 * @param what       names the work in error messages, e.g. "CSDP solve of LMI (18)"
 * @param work       called in the child with the directory (already the working directory);
 *                   it may write files there, e.g. a parameter file
 * @throws SolverError on a non-zero exit, a signal, a timeout or a missing or short result
 */
IsolatedOutcome runIsolated(const std::string& what,
                            const std::function<std::string(const std::string& dir)>& work,
                            const IsolatedOptions& options);

}  // namespace ncs
