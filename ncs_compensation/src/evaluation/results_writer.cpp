#include "ncs_compensation/evaluation/results_writer.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"

namespace ncs {
namespace {

std::ofstream openForWrite(const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw IoError(path, std::string("cannot be opened for writing: ") + std::strerror(errno));
  }
  return out;
}

std::string columns(const std::string& prefix, int count) {
  std::string out;
  for (int i = 1; i <= count; ++i) out += "," + prefix + std::to_string(i);
  return out;
}

void appendVector(std::string& line, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) line += "," + formatDouble(v(i));
}

}  // namespace

void makeDirectories(const std::string& dir) {
  std::string partial;
  std::stringstream ss(dir);
  std::string part;
  if (!dir.empty() && dir[0] == '/') partial = "/";
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      throw IoError(partial, std::string("cannot create the directory: ") + std::strerror(errno));
    }
  }
}

std::string trajectoryHeader(int states, int outputs, int inputs) {
  const std::string setpoint = outputs <= 1 ? "setpoint" : columns("setpoint", outputs).substr(1);
  return "k," + setpoint + columns("x", states) + columns("y", outputs) + columns("u", inputs) +
         ",age,source_k,held";
}

void writeTrajectory(const std::string& dir, const LoopResult& result, const RunMetrics& metrics) {
  const std::string variant_dir = dir + "/" + loopName(result);
  makeDirectories(variant_dir);
  std::ofstream out = openForWrite(variant_dir + "/trajectory.csv");
  const auto& rows = result.rows;
  const int n = rows.empty() ? 0 : static_cast<int>(rows.front().x.size());
  const int p = rows.empty() ? 0 : static_cast<int>(rows.front().y.size());
  const int q = rows.empty() ? 0 : static_cast<int>(rows.front().u.size());
  out << trajectoryHeader(n, p, q) << "\n";
  for (const auto& row : rows) {
    std::string line = std::to_string(row.k);
    appendVector(line, row.setpoint);
    appendVector(line, row.x);
    appendVector(line, row.y);
    appendVector(line, row.u);
    line += "," + std::to_string(row.age) + "," + std::to_string(row.source_k) + "," +
            (row.held ? "1" : "0");
    out << line << "\n";
  }
  std::ofstream steps = openForWrite(variant_dir + "/steps.csv");
  steps << "start_k,end_k,change,iae,ise,overshoot_pct,settling_steps,steady_state_error\n";
  for (const auto& s : metrics.steps) {
    steps << s.start_k << "," << s.end_k << "," << formatDouble(s.change) << ","
          << formatDouble(s.iae) << "," << formatDouble(s.ise) << ","
          << formatDouble(s.overshoot_pct) << "," << formatDouble(s.settling_steps) << ","
          << formatDouble(s.steady_state_error) << "\n";
  }
}

void writeSummary(const std::string& dir, const std::vector<LoopResult>& results,
                  const std::vector<RunMetrics>& metrics, const RunInfo& info) {
  makeDirectories(dir);
  std::ofstream csv = openForWrite(dir + "/summary.csv");
  csv << "variant,iae,ise,overshoot_pct,settling_steps,max_age,held_steps,deadline_misses\n";
  std::ofstream md = openForWrite(dir + "/summary.md");
  md << "# " << info.scenario_name << "\n\n"
     << "- scenario file: `" << info.scenario_file << "`\n"
     << "- seed: " << info.seed << "\n"
     << "- sampling period: " << formatDouble(info.sampling_period_s) << " s\n"
     << "- produced by: " << info.source << "\n\n"
     << "| variant | IAE | ISE | overshoot % | settling steps (2 %) | max age | held steps | "
        "deadline misses |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  char cell[64];
  auto fixed = [&cell](double v, int digits) {
    std::snprintf(cell, sizeof(cell), "%.*f", digits, v);
    return std::string(cell);
  };
  for (size_t i = 0; i < results.size(); ++i) {
    const RunMetrics& m = metrics[i];
    const std::string name = loopName(results[i]);
    csv << name << "," << formatDouble(m.iae) << "," << formatDouble(m.ise) << ","
        << formatDouble(m.overshoot_pct) << "," << formatDouble(m.settling_steps) << ","
        << m.max_age << "," << m.held_steps << "," << m.deadline_misses << "\n";
    md << "| " << name << " | " << fixed(m.iae, 3) << " | " << fixed(m.ise, 3) << " | "
       << fixed(m.overshoot_pct, 1) << " | "
       << (std::isnan(m.settling_steps) ? std::string("not settled") : fixed(m.settling_steps, 0))
       << " | " << m.max_age << " | " << m.held_steps << " | " << m.deadline_misses << " |\n";
  }
  md << "\nIAE and ISE are sums over samples k = 0..N-1 of |h - y| and (h - y)^2; overshoot and "
        "settling are the worst over the set-point steps (per-step figures in "
        "`<variant>/steps.csv`).\n";
}

void writeSeedSummary(const std::string& dir, const std::vector<SeedMetrics>& runs,
                      const RunInfo& info) {
  makeDirectories(dir);
  std::ofstream csv = openForWrite(dir + "/seeds.csv");
  csv << "seed,variant,iae,ise,overshoot_pct,settling_steps,max_age,held_steps\n";
  for (const auto& r : runs) {
    const RunMetrics& m = r.metrics;
    csv << r.seed << "," << toString(r.variant) << "," << formatDouble(m.iae) << ","
        << formatDouble(m.ise) << "," << formatDouble(m.overshoot_pct) << ","
        << formatDouble(m.settling_steps) << "," << m.max_age << "," << m.held_steps << "\n";
  }
  struct Stat {
    double sum = 0, sq = 0, lo = INFINITY, hi = -INFINITY;
    int count = 0;
    void add(double v) {
      if (std::isnan(v)) return;
      sum += v;
      sq += v * v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      ++count;
    }
    double mean() const { return count ? sum / count : NAN; }
    double stddev() const {
      return count > 1 ? std::sqrt(std::max(0.0, (sq - sum * sum / count) / (count - 1))) : 0.0;
    }
  };
  std::ofstream out = openForWrite(dir + "/seeds_summary.csv");
  out << "variant,seeds,metric,mean,std,min,max,not_settled\n";
  std::ofstream md = openForWrite(dir + "/seeds_summary.md");
  md << "# " << info.scenario_name << " over seeds\n\n"
     << "| variant | seeds | IAE mean ± std | ISE mean ± std | overshoot % mean ± std | "
        "settling steps mean (max) | not settled | max age | IAE / delay-free median (max) |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  // The delay-free IAE of each seed, to compare every loop with the one without the network.
  std::map<uint64_t, double> free_iae;
  for (const auto& r : runs)
    if (r.variant == Variant::kDelayFree) free_iae[r.seed] = r.metrics.iae;
  char cell[200];
  for (Variant v : allVariants()) {
    Stat iae, ise, overshoot, settling, age, ratio;
    std::vector<double> ratios;
    int seeds = 0, not_settled = 0;
    for (const auto& r : runs) {
      if (r.variant != v) continue;
      ++seeds;
      const auto free = free_iae.find(r.seed);
      if (free != free_iae.end() && free->second > 0.0) {
        ratios.push_back(r.metrics.iae / free->second);
        ratio.add(ratios.back());
      }
      iae.add(r.metrics.iae);
      ise.add(r.metrics.ise);
      overshoot.add(r.metrics.overshoot_pct);
      settling.add(r.metrics.settling_steps);
      age.add(static_cast<double>(r.metrics.max_age));
      not_settled += std::isnan(r.metrics.settling_steps) ? 1 : 0;
    }
    if (seeds == 0) continue;
    const std::pair<const char*, const Stat*> stats[] = {{"iae", &iae},
                                                         {"ise", &ise},
                                                         {"overshoot_pct", &overshoot},
                                                         {"settling_steps", &settling},
                                                         {"max_age", &age},
                                                         {"iae_over_delay_free", &ratio}};
    for (const auto& s : stats) {
      if (s.second->count == 0 && s.second == &ratio) continue;  // no delay-free run to compare
      out << toString(v) << "," << seeds << "," << s.first << "," << formatDouble(s.second->mean())
          << "," << formatDouble(s.second->stddev()) << "," << formatDouble(s.second->lo) << ","
          << formatDouble(s.second->hi) << "," << (s.second == &settling ? not_settled : 0) << "\n";
    }
    std::sort(ratios.begin(), ratios.end());
    const size_t half = ratios.size() / 2;
    const double median = ratios.empty()           ? NAN
                          : ratios.size() % 2 == 1 ? ratios[half]
                                                   : 0.5 * (ratios[half - 1] + ratios[half]);
    std::snprintf(
        cell, sizeof(cell),
        "| %s | %d | %.3f ± %.3f | %.3f ± %.3f | %.1f ± %.1f | %.1f (%.0f) | %d | %.0f | %.4f "
        "(%.4f) |\n",
        toString(v).c_str(), seeds, iae.mean(), iae.stddev(), ise.mean(), ise.stddev(),
        overshoot.mean(), overshoot.stddev(), settling.mean(), settling.hi, not_settled, age.hi,
        median, ratio.hi);
    md << cell;
  }
}

LoopResult readTrajectory(const std::string& path, Variant variant, int states, int outputs,
                          int inputs) {
  std::ifstream in(path);
  if (!in) {
    throw IoError(path, std::string("cannot be opened for reading: ") + std::strerror(errno));
  }
  LoopResult result;
  result.variant = variant;
  std::string line;
  std::getline(in, line);
  const std::string expected = trajectoryHeader(states, outputs, inputs);
  if (line != expected) {
    throw ConfigError(path + ":1", "header '" + line + "'", "must be '" + expected + "'");
  }
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    const size_t expected_cells = 1 + outputs + states + outputs + inputs + 3;
    if (cells.size() != expected_cells) {
      throw ConfigError(path + ":" + std::to_string(line_number),
                        std::to_string(cells.size()) + " cells",
                        "must have " + std::to_string(expected_cells) + " cells");
    }
    StepRecord row;
    size_t c = 0;
    auto vec = [&](int size) {
      Eigen::VectorXd v(size);
      for (int i = 0; i < size; ++i) v(i) = std::stod(cells[c++]);
      return v;
    };
    row.k = std::stoll(cells[c++]);
    row.setpoint = vec(outputs);
    row.x = vec(states);
    row.y = vec(outputs);
    row.u = vec(inputs);
    row.age = std::stoll(cells[c++]);
    row.source_k = std::stoll(cells[c++]);
    row.held = cells[c++] == "1";
    result.rows.push_back(std::move(row));
  }
  return result;
}

}  // namespace ncs
