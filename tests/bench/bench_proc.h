// /proc readings shared by the benchmark probes (tests/bench): CPU time and resident memory of
// the processes a roslaunch started. Prints nothing, asserts nothing.
#pragma once

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ncs_bench {

/// One process at one instant.
struct ProcInfo {
  std::string name;     ///< its __name:= argument, "" when it has none
  double cpu_s = 0.0;   ///< utime + stime since it started, seconds
  double rss_kb = 0.0;  ///< resident set (VmRSS), kB
};

/// The direct children of @p parent_pid (roslaunch starts every node as its child), by pid.
inline std::map<int, ProcInfo> readChildren(int parent_pid) {
  std::map<int, ProcInfo> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  while (dirent* e = readdir(d)) {
    const std::string pid = e->d_name;
    if (pid.empty() || !std::all_of(pid.begin(), pid.end(), ::isdigit)) continue;
    std::ifstream st("/proc/" + pid + "/stat");
    std::string line;
    if (!std::getline(st, line)) continue;
    const size_t close = line.rfind(')');
    if (close == std::string::npos || close + 2 > line.size()) continue;
    std::istringstream rest(line.substr(close + 2));
    std::vector<std::string> f;
    std::string w;
    while (rest >> w) f.push_back(w);
    // Fields after the name: state(0) ppid(1) ... utime(11) stime(12).
    if (f.size() < 13 || std::stoi(f[1]) != parent_pid) continue;
    ProcInfo p;
    p.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / hz;
    std::ifstream cl("/proc/" + pid + "/cmdline");
    std::string arg;
    while (std::getline(cl, arg, '\0')) {
      if (arg.rfind("__name:=", 0) == 0) p.name = arg.substr(8);
    }
    std::ifstream status("/proc/" + pid + "/status");
    while (std::getline(status, line)) {
      if (line.rfind("VmRSS:", 0) == 0) p.rss_kb = std::stod(line.substr(6));
    }
    out[std::stoi(pid)] = p;
  }
  closedir(d);
  return out;
}

}  // namespace ncs_bench
