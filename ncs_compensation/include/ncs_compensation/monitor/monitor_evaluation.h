/**
 * @file monitor_evaluation.h
 * @brief evaluate_delay_monitor: the monitor's false alarms per hour on a stationary age chain and
 *        its detection delay when the chain switches, by simulating the age chain (issue 16).
 */
#pragma once

#include <iosfwd>

namespace ncs {

/// The tool's main (usage: evaluate_delay_monitor --help); returns an ExitCode.
int runEvaluateDelayMonitor(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace ncs
