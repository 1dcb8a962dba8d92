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
#include <utility>
#include <vector>

namespace ncs_bench {

/// One process at one instant.
struct ProcInfo {
  std::string name;     ///< its __name:= argument, "" when it has none
  double cpu_s = 0.0;   ///< utime + stime since it started, seconds
  double rss_kb = 0.0;  ///< resident set (VmRSS), kB
  /// Its threads by tid: (name as the kernel keeps it, utime + stime in seconds). The loop's
  /// threads are named (promoteToRealtime); roscpp's carry the process's name.
  std::map<int, std::pair<std::string, double>> threads;
};

/// The fields after the name of a /proc stat line, and the name (between the outer parentheses).
inline bool parseStat(const std::string& line, std::string* name, std::vector<std::string>* f) {
  const size_t open = line.find('(');
  const size_t close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close + 2 > line.size())
    return false;
  *name = line.substr(open + 1, close - open - 1);
  std::istringstream rest(line.substr(close + 2));
  std::string w;
  f->clear();
  while (rest >> w) f->push_back(w);
  return f->size() >= 13;  // state(0) ppid(1) ... utime(11) stime(12)
}

/// The threads of process @p pid (see ProcInfo::threads).
inline std::map<int, std::pair<std::string, double>> readThreads(const std::string& pid,
                                                                 double hz) {
  std::map<int, std::pair<std::string, double>> out;
  DIR* d = opendir(("/proc/" + pid + "/task").c_str());
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string tid = e->d_name;
    if (tid.empty() || !std::all_of(tid.begin(), tid.end(), ::isdigit)) continue;
    std::ifstream st("/proc/" + pid + "/task/" + tid + "/stat");
    std::string line, name;
    std::vector<std::string> f;
    if (!std::getline(st, line) || !parseStat(line, &name, &f)) continue;
    out[std::stoi(tid)] = {name, (std::stod(f[11]) + std::stod(f[12])) / hz};
  }
  closedir(d);
  return out;
}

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
    std::string line, comm;
    std::vector<std::string> f;
    if (!std::getline(st, line) || !parseStat(line, &comm, &f)) continue;
    if (std::stoi(f[1]) != parent_pid) continue;
    ProcInfo p;
    p.cpu_s = (std::stod(f[11]) + std::stod(f[12])) / hz;
    p.threads = readThreads(pid, hz);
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
