#include "ncs_compensation/cli/tool_runner.h"

#include <iostream>
#include <new>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/exit_codes.h"

namespace ncs {

int runTool(int argc, char** argv, const std::string& name, const char* usage, const ToolBody& body,
            std::ostream& err, const ToolErrorClassifier& classify) {
  try {
    return body(argc, argv);
  } catch (const UsageError& e) {
    err << name << ": " << e.what() << "\n" << usage;
    return kExitUsage;
  } catch (const ConfigError& e) {
    err << name << ": " << e.what() << "\n";
    return e.exitCode();
  } catch (const IoError& e) {
    err << name << ": " << e.what() << "\n";
    return kExitIo;
  } catch (const std::bad_alloc&) {
    // Sizes are checked before allocating (docs/testing.md "Resource bounds"): this is the rest.
    err << name
        << ": out of memory (std::bad_alloc): the input needs more memory than this machine has\n";
    return kExitOutOfMemory;
  } catch (const std::exception& e) {
    if (classify) {
      const int code = classify(e, err);
      if (code >= 0) return code;
    }
    err << name << ": internal error (please report): " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    err << name << ": internal error (please report): an exception of unknown type\n";
    return kExitInternal;
  }
}

int runTool(int argc, char** argv, const std::string& name, const char* usage, const ToolBody& body,
            const ToolErrorClassifier& classify) {
  return runTool(argc, argv, name, usage, body, std::cerr, classify);
}

}  // namespace ncs
