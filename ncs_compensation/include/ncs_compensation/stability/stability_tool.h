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
#include "ncs_compensation/stability/lmi_condition.h"
#include "ncs_compensation/stability/ms_stability.h"

namespace ncs {

/**
 * @brief Refuses (ConfigError naming controller.m) an extended model whose mean-square test
 *        (the dense operator for @p ms_method dense, the Krylov basis otherwise) or LMI Schur
 *        complement (the unknowns of @p form; reduced: of its structure at the scenario's D, E1,
 *        E2) would exceed the memory bound (common/resource_bound.h).
 */
void requireStabilitySizes(const Scenario& scenario, const MarkovChain& chain,
                           MsMethod ms_method = MsMethod::kKrylov, LmiForm form = LmiForm::kReduced,
                           Formulation formulation = Formulation::kDerived);

/// The tool's main: parses @p argv, runs the analysis, prints to @p out / @p err.
int runCheckStability(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace ncs
