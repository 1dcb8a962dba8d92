/**
 * @file results_csv.h
 * @brief Readers of the results contract files the whole-loop tests check (docs/results_contract.md
 *        ): `<variant>/counters.csv`, `<variant>/receipts.csv` and `<variant>/proxy_events.csv`.
 */
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ncs_test {

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

/// counters.csv as "node.name" -> value.
inline std::map<std::string, uint64_t> readCounters(const std::string& variant_dir) {
  std::ifstream in(variant_dir + "/counters.csv");
  std::string line;
  std::getline(in, line);
  std::map<std::string, uint64_t> out;
  while (std::getline(in, line)) {
    const auto c = split(line);
    out[c.at(0) + "." + c.at(1)] = std::stoull(c.at(2));
  }
  return out;
}

struct Receipt {
  std::string stream, verdict;
  uint64_t session = 0, sequence = 0;
  int64_t source_k = 0;
};

inline std::vector<Receipt> readReceipts(const std::string& variant_dir) {
  std::ifstream in(variant_dir + "/receipts.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "stream,session,sequence,source_k,t_received,verdict");
  std::vector<Receipt> receipts;
  while (std::getline(in, line)) {
    const auto c = split(line);
    Receipt r;
    r.stream = c.at(0);
    r.session = std::stoull(c.at(1));
    r.sequence = std::stoull(c.at(2));
    r.source_k = std::stoll(c.at(3));
    r.verdict = c.at(5);
    receipts.push_back(r);
  }
  return receipts;
}

/// One row of proxy_events.csv (the proxies' ground truth).
struct Event {
  std::string stream, decision;
  uint64_t session = 0, sequence = 0;
  int64_t source_k = 0;
  int state = -1;
  double t_out = 0.0;
};

inline std::vector<Event> readProxyEvents(const std::string& variant_dir) {
  std::ifstream in(variant_dir + "/proxy_events.csv");
  std::string line;
  std::getline(in, line);
  std::vector<Event> events;
  while (std::getline(in, line)) {
    const auto c = split(line);
    Event e;
    e.stream = c.at(0);
    e.session = std::stoull(c.at(1));
    e.sequence = std::stoull(c.at(2));
    e.source_k = std::stoll(c.at(3));
    e.state = std::stoi(c.at(5));
    e.decision = c.at(6);
    e.t_out = std::stod(c.at(8));
    events.push_back(e);
  }
  return events;
}

}  // namespace ncs_test
