/**
 * @file tool_runner.h
 * @brief The one skeleton of the command-line tools: a main of one line over runTool(), which
 *        maps every exception onto the exit-code table (common/exit_codes.h).
 *
 * Ladder: UsageError -> 2 (message and usage text), ConfigError -> its exitCode() (3, or a finer
 * class), IoError -> 4, std::bad_alloc -> 7 ("out of memory"), a tool-specific class recognised by
 * the optional @p classify hook -> its code, anything else -> 5 "internal error (please report)".
 */
#pragma once

#include <exception>
#include <functional>
#include <iosfwd>
#include <string>

namespace ncs {

/// The tool's work: parses @p argv (CliArgs), returns kExitOk / kExitFailure, throws otherwise.
using ToolBody = std::function<int(int argc, char** argv)>;

/// A tool's own exception classes: returns the exit code (and writes the message to @p err) for
/// an exception it knows, or -1 to leave it to the ladder.
using ToolErrorClassifier = std::function<int(const std::exception& e, std::ostream& err)>;

/**
 * @param name   the tool's name, prefixed to every message ("name: ...")
 * @param usage  printed after a UsageError
 * @param err    where the messages go (std::cerr in the mains; a string stream in unit tests)
 * @return the exit code
 */
int runTool(int argc, char** argv, const std::string& name, const char* usage, const ToolBody& body,
            std::ostream& err, const ToolErrorClassifier& classify = {});

/// The same, messages on std::cerr.
int runTool(int argc, char** argv, const std::string& name, const char* usage, const ToolBody& body,
            const ToolErrorClassifier& classify = {});

}  // namespace ncs
