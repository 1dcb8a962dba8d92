#include "ncs_compensation/fit/fit_report.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "ncs_compensation/common/config_error.h"
#include "ncs_compensation/common/matrix_format.h"
#include "ncs_compensation/common/yaml_reader.h"
#include "ncs_compensation/fit/horizon_advice.h"

namespace ncs {
namespace {

std::string censoringText(const TransitionStatistics& stats) {
  const std::string top = std::to_string(stats.states.back());
  return "ages above " + top + " are observations of the top state " + top +
         ", read as 'age >= " + top + "'";
}

// Counts as integers: formatDouble's shortest form would write 20 as "2e+01".
void emitCounts(YAML::Emitter& out, const Eigen::MatrixXd& counts) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < counts.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < counts.cols(); ++j) out << static_cast<long long>(counts(i, j));
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

std::string fixed4(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4f", v);
  return buffer;
}

}  // namespace

std::string fitYaml(const FitSource& source, const TransitionStatistics& stats,
                    const MarkovFitOptions& options, const MarkovFitResult& result) {
  YAML::Emitter out;
  out << YAML::Comment("fit_delay_chain: age chain P^r of eq. (6), fitted to " + source.path);
  out << YAML::BeginMap;
  out << YAML::Key << "states" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int64_t s : result.states) out << s;
  out << YAML::EndSeq;
  out << YAML::Key << "transition_matrix" << YAML::Value;
  emitMatrix(out, result.P);
  out << YAML::Key << "confidence" << YAML::Value << formatDouble(options.confidence);
  out << YAML::Key << "ci_lower" << YAML::Value;
  emitMatrix(out, result.ci_lower);
  out << YAML::Key << "ci_upper" << YAML::Value;
  emitMatrix(out, result.ci_upper);
  out << YAML::Key << "standard_error" << YAML::Value;
  emitMatrix(out, result.standard_error);
  out << YAML::Key << "stationary" << YAML::Value;
  emitVector(out, result.stationary);
  out << YAML::Key << "counts" << YAML::Value;
  emitCounts(out, stats.oneStepCounts());
  out << YAML::Key << "gap_counts" << YAML::Value << YAML::BeginSeq;
  for (const auto& [g, c] : stats.counts) {
    if (g == 1) continue;
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "gap" << YAML::Value << g << YAML::Key
        << "counts" << YAML::Value;
    emitCounts(out, c);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "log_likelihood" << YAML::Value << formatDouble(result.log_likelihood);
  out << YAML::Key << "n_samples" << YAML::Value << stats.n_samples;
  out << YAML::Key << "n_transitions" << YAML::Value << stats.n_transitions;
  out << YAML::Key << "n_gaps" << YAML::Value << stats.n_gaps;
  out << YAML::Key << "n_missing_samples" << YAML::Value << stats.n_missing;
  out << YAML::Key << "n_censored" << YAML::Value << stats.n_censored;
  out << YAML::Key << "censored_ages" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [age, count] : stats.censored_ages)
    out << YAML::Key << age << YAML::Value << count;
  out << YAML::EndMap;
  out << YAML::Key << "censoring" << YAML::Value << censoringText(stats);
  out << YAML::Key << "n_no_packet" << YAML::Value << stats.n_no_packet;
  out << YAML::Key << "n_outside_k_range" << YAML::Value << stats.n_outside_k_range;
  if (!stats.k_range.all()) {
    out << YAML::Key << "k_range" << YAML::Flow << YAML::BeginSeq << stats.k_range.min_k
        << stats.k_range.max_k << YAML::EndSeq;
  }
  out << YAML::Key << "n_segments" << YAML::Value << stats.n_segments;
  out << YAML::Key << "unobserved_rows" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int64_t s : result.unobserved_rows) out << s;
  out << YAML::EndSeq;
  out << YAML::Key << "structure" << YAML::Value << chainStructureName(options.structure);
  out << YAML::Key << "prior_alpha" << YAML::Value << formatDouble(options.prior_alpha);
  out << YAML::Key << "input" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "path" << YAML::Value << source.path;
  out << YAML::Key << "kind" << YAML::Value << source.kind;
  out << YAML::Key << (source.kind == "bag" ? "topic" : "column") << YAML::Value << source.field;
  out << YAML::Key << "k_marks_gaps" << YAML::Value << source.k_marks_gaps;
  out << YAML::EndMap;
  out << YAML::Key << "solver" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "termination" << YAML::Value << result.solver.termination;
  out << YAML::Key << "iterations" << YAML::Value << result.solver.iterations;
  out << YAML::Key << "final_cost" << YAML::Value << formatDouble(result.solver.final_cost);
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void writeFitYaml(const std::string& path, const FitSource& source,
                  const TransitionStatistics& stats, const MarkovFitOptions& options,
                  const MarkovFitResult& result) {
  const std::string text = fitYaml(source, stats, options, result);
  std::ofstream out(path);
  if (!out) throw IoError(path, "cannot be opened for writing (check the directory exists)");
  out << text;
  out.close();
  if (!out) throw IoError(path, "writing failed");
}

/// The held fraction the horizon advice of the table aims under.
constexpr double kFitHoldTarget = 0.01;

std::string fitTable(const FitSource& source, const TransitionStatistics& stats,
                     const MarkovFitOptions& options, const MarkovFitResult& result) {
  const auto n = static_cast<Eigen::Index>(result.states.size());
  const Eigen::MatrixXd counts = stats.oneStepCounts();
  std::string t;
  t += "input       " + source.path + " (" + source.kind + ", " +
       (source.kind == "bag" ? "topic " : "column ") + source.field +
       (source.k_marks_gaps ? ", k marks gaps" : "") + ")\n";
  t += "samples     " + std::to_string(stats.n_samples) + " used, " +
       std::to_string(stats.n_censored) + " censored (" + censoringText(stats) + "), " +
       std::to_string(stats.n_no_packet) + " no packet (skipped)" +
       (stats.k_range.all() ? std::string()
                            : ", " + std::to_string(stats.n_outside_k_range) +
                                  " outside --k-range " + std::to_string(stats.k_range.min_k) +
                                  ":" + std::to_string(stats.k_range.max_k) + " (skipped)") +
       "\n";
  t += "transitions " + std::to_string(stats.n_transitions) + " scored, " +
       std::to_string(stats.n_gaps) + " over gaps (" + std::to_string(stats.n_missing) +
       " samples missing), " + std::to_string(stats.n_segments) + " segment(s)\n";
  t += "model       structure " + std::string(chainStructureName(options.structure)) +
       ", prior alpha " + formatDouble(options.prior_alpha) + ", " +
       formatDouble(100.0 * options.confidence) +
       " % intervals [lower, upper], n = one-step count\n\n";
  char cell[96];
  std::snprintf(cell, sizeof(cell), "%10s", "from \\ to");
  t += cell;
  for (Eigen::Index j = 0; j < n; ++j) {
    std::snprintf(cell, sizeof(cell), " | %-31lld", static_cast<long long>(result.states[j]));
    t += cell;
  }
  t += "\n";
  for (Eigen::Index i = 0; i < n; ++i) {
    std::snprintf(cell, sizeof(cell), "%10lld", static_cast<long long>(result.states[i]));
    t += cell;
    for (Eigen::Index j = 0; j < n; ++j) {
      std::snprintf(cell, sizeof(cell), " | %s [%s, %s] n=%-6.0f", fixed4(result.P(i, j)).c_str(),
                    fixed4(result.ci_lower(i, j)).c_str(), fixed4(result.ci_upper(i, j)).c_str(),
                    counts(i, j));
      t += cell;
    }
    t += "\n";
  }
  t += "\nstationary ";
  for (Eigen::Index i = 0; i < n; ++i)
    t += " " + std::to_string(result.states[i]) + ": " + fixed4(result.stationary(i));
  t += "\nunobserved  ";
  if (result.unobserved_rows.empty()) t += "none";
  for (int64_t s : result.unobserved_rows) t += std::to_string(s) + " ";
  if (!result.unobserved_rows.empty())
    t += "(no transition starts there: uniform over the allowed entries)";
  // Which packet horizon the fitted network needs (issue 16): the held fraction per H.
  t += "\n" + horizonAdviceText(horizonAdvice(result.states, result.stationary,
                                              stats.n_censored > 0, kFitHoldTarget));
  t += "log L       " + formatDouble(result.log_likelihood) + "\nsolver      " +
       result.solver.termination + " after " + std::to_string(result.solver.iterations) +
       " iterations, final cost " + formatDouble(result.solver.final_cost) + "\n";
  return t;
}

}  // namespace ncs
