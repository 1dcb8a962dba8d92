/**
 * @file fit_report.h
 * @brief fit.yaml and the stdout table of fit_delay_chain.
 *
 * fit.yaml is read by the delay proxy's Markov model and by the stability tool through
 * YamlReader + MarkovChain: top-level `states: [..]` and `transition_matrix: [[..]]` (rows
 * stochastic to 1e-9), numbers with round-trip precision. The other keys are documented in
 * docs/fit.md.
 */
#pragma once

#include <string>

#include "ncs_compensation/fit/markov_fit.h"

namespace ncs {

/// What was fitted, for the report.
struct FitSource {
  std::string path;
  std::string kind;   ///< "csv" or "bag"
  std::string field;  ///< CSV column or bag topic
  bool k_marks_gaps = false;
};

/// The whole fit.yaml document.
std::string fitYaml(const FitSource& source, const TransitionStatistics& stats,
                    const MarkovFitOptions& options, const MarkovFitResult& result);
/// Writes fitYaml() to @p path; throws std::runtime_error naming the path when it cannot.
void writeFitYaml(const std::string& path, const FitSource& source,
                  const TransitionStatistics& stats, const MarkovFitOptions& options,
                  const MarkovFitResult& result);
/// The human-readable table printed on stdout.
std::string fitTable(const FitSource& source, const TransitionStatistics& stats,
                     const MarkovFitOptions& options, const MarkovFitResult& result);

}  // namespace ncs
