/**
 * @file resource_bound.h
 * @brief Sizes whose memory would exceed the machine are refused before anything is allocated
 *        (docs/testing.md "Resource bounds").
 */
#pragma once

#include <string>

namespace ncs {

/// The bound on the estimated memory of one tool run: 2 GiB.
constexpr double kMemoryBoundBytes = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// "512 MiB", "3.5 GiB", "1.2e+06 GiB": a byte count for a message.
std::string formatBytes(double bytes);

/**
 * @brief Throws ConfigError(@p where, @p value, "needs an estimated <bytes> of memory (<what>),
 *        above the bound of 2 GiB") when @p bytes > kMemoryBoundBytes.
 * @param what what the memory holds, e.g. "the mean-square operator, 4 modes x N^2 = 64"
 */
void requireMemoryWithinBound(const std::string& where, const std::string& value, double bytes,
                              const std::string& what);

}  // namespace ncs
