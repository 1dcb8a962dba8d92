/**
 * @file late_instants.h
 * @brief What a real-time rostest allows of the machine it runs on, and the replay check that
 *        goes with it.
 *
 * The tests run on shared machines. A loop thread kept off the CPU for longer than the slack of
 * an instant makes that instant late: the plant holds its input (a deadline miss) or a packet
 * reaches the actuator a period later than the proxy drew (a larger age). On an idle machine
 * this never happened (docs/benchmarks.md); on CI's host, 4 of the rostests once saw 1 to 12
 * late instants in 200 to 300 steps. So a test that checks the loop on time allows up to
 * kLateFraction of its instants to be late, prints how many were, and checks every other
 * instant exactly. A fault of the loop is systematic (a wrong phase or grid makes every instant
 * late) and still fails; the benchmarks, not the tests, say how often the loop misses.
 */
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "ncs_compensation/evaluation/replay.h"

namespace ncs_test {

/// Fraction of a run's instants a real-time test lets be late.
constexpr double kLateFraction = 0.05;

/// Late instants allowed in a run of @p instants (at least one).
inline uint64_t lateAllowance(uint64_t instants) {
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(kLateFraction * instants)));
}

/**
 * @brief The logged run equals the core simulator replayed with its ages (to 1e-9 relative),
 *        over every row before the first deadline miss; @p steps rows were logged, and the
 *        comparison covered all of them unless a miss stopped it. Prints what was compared.
 */
inline void expectReplayExact(const ncs::ReplayReport& r, int64_t steps, const std::string& what) {
  EXPECT_EQ(r.rows, static_cast<size_t>(steps)) << what;
  if (!r.first_deadline_miss_k) EXPECT_EQ(r.rows_compared, static_cast<size_t>(steps)) << what;
  EXPECT_TRUE(r.ages_equal) << what << ": " << r.first_difference;
  EXPECT_LE(r.max_rel_error_x, 1e-9) << what;
  EXPECT_LE(r.max_rel_error_u, 1e-9) << what;
  if (r.first_deadline_miss_k) {
    std::printf("%s: replay compared %zu of %zu rows (deadline miss at k = %ld)\n", what.c_str(),
                r.rows_compared, r.rows, static_cast<long>(*r.first_deadline_miss_k));
  }
}

}  // namespace ncs_test
