#include "ncs_compensation/cli/cli_args.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/yaml_reader.h"

namespace ncs {

CliArgs::CliArgs(int argc, char** argv, const std::set<std::string>& with_value,
                 const std::set<std::string>& flags) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) {
      positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2), value;
    const size_t eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (flags.count(name) && !inline_value) {
      flags_.insert(name);
    } else if (with_value.count(name)) {
      if (!inline_value) {
        if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value");
        value = argv[++i];
      }
      values_[name] = value;
      all_values_[name].push_back(value);
    } else {
      throw UsageError("unknown option --" + name);
    }
  }
}

std::string CliArgs::get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string CliArgs::require(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("option --" + name + " is required");
  return it->second;
}

std::vector<std::string> CliArgs::getAll(const std::string& name) const {
  const auto it = all_values_.find(name);
  return it == all_values_.end() ? std::vector<std::string>() : it->second;
}

double CliArgs::getDouble(const std::string& name, double fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(v)) {
    throw UsageError("option --" + name + ": value '" + it->second + "' must be a finite number");
  }
  return v;
}

int64_t CliArgs::getInt(const std::string& name, int64_t fallback) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0' || errno == ERANGE) {
    throw UsageError("option --" + name + ": value '" + it->second + "' must be an integer");
  }
  return v;
}

namespace {

// Calls add(lo, hi) for each item of "1-3,5" (a single value: lo == hi).
template <typename Add>
void forEachRange(const std::string& spec, const std::string& where, Add add) {
  std::stringstream ss(spec);
  std::string part;
  auto toInt = [&](const std::string& text) {
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0') {
      throw UsageError(where + ": '" + spec + "' must be a list like 1-3 or 0,1,2,3");
    }
    return static_cast<int64_t>(v);
  };
  while (std::getline(ss, part, ',')) {
    const size_t dash = part.find('-', 1);
    if (dash == std::string::npos) {
      const int64_t v = toInt(part);
      add(v, v);
    } else {
      const int64_t lo = toInt(part.substr(0, dash)), hi = toInt(part.substr(dash + 1));
      if (hi < lo) throw UsageError(where + ": range '" + part + "' must be increasing");
      add(lo, hi);
    }
  }
}

}  // namespace

double integerSetSize(const std::string& spec, const std::string& where) {
  double count = 0.0;
  forEachRange(spec, where, [&](int64_t lo, int64_t hi) {
    count += static_cast<double>(hi) - static_cast<double>(lo) + 1.0;
  });
  return count;
}

std::vector<int64_t> parseIntegerSet(const std::string& spec, const std::string& where) {
  std::vector<int64_t> out;
  forEachRange(spec, where, [&](int64_t lo, int64_t hi) {
    for (int64_t v = lo; v <= hi; ++v) out.push_back(v);
  });
  if (out.empty()) throw UsageError(where + ": '" + spec + "' lists no values");
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Eigen::MatrixXd matrixOption(const CliArgs& args, const std::string& name) {
  if (!args.has(name)) return Eigen::MatrixXd();
  const std::string text = args.get(name, "");
  try {
    return YamlReader::fromString("M: " + text, "--" + name).getMatrix("M");
  } catch (const ConfigError& e) {
    throw UsageError("--" + name + ": '" + text + "' is not a matrix [[a, b], [c, d]] (" +
                     e.rule() + ")");
  }
}

}  // namespace ncs
