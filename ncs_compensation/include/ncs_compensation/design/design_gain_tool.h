/**
 * @file design_gain_tool.h
 * @brief The command line of `design_gain` (docs/stability.md "Designing a gain (design_gain)").
 *
 * Exit codes: 0 designed and written, 2 usage, 3 bad configuration or input data, 4 file I/O,
 * 5 internal error, 6 solver failure (CSDP), 7 out of memory (common/exit_codes.h).
 */
#pragma once

#include <iosfwd>

namespace ncs {

/// The tool's main: parses @p argv, designs the gain, prints to @p out / @p err.
int runDesignGain(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace ncs
