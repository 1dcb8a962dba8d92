/**
 * @file stability_tool.h
 * @brief The command line of `check_stability` (docs/stability.md).
 *
 * Exit codes: 0 analysed (whatever the verdict), 1 with --require-stable when the verdict is not
 * "nominally mean-square stable and (18) feasible", 2 usage, 3 bad configuration or input data,
 * 4 file I/O, 5 internal error, 6 solver failure (CSDP exit, crash, timeout or a failing return
 * code), 7 out of memory (common/exit_codes.h).
 */
#pragma once

#include <iosfwd>

#include "ncs_compensation/loop/scenario.h"

namespace ncs {

/**
 * @brief Refuses (ConfigError naming controller.m) an extended model whose mean-square operator or
 *        LMI Schur complement would exceed the memory bound (common/resource_bound.h).
 */
void requireStabilitySizes(const Scenario& scenario, const MarkovChain& chain);

/// The tool's main: parses @p argv, runs the analysis, prints to @p out / @p err.
int runCheckStability(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace ncs
