#include "ncs_compensation/fit/fit_tool.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "ncs_compensation/cli/cli_args.h"
#include "ncs_compensation/cli/tool_runner.h"
#include "ncs_compensation/fit/fit_report.h"
#include "ncs_compensation/fit/markov_fit.h"

namespace ncs {
namespace {

const char* kUsage =
    "usage: fit_delay_chain --input PATH [options]\n"
    "Fits the age chain P^r (paper eq. 6) to logged ages by maximum likelihood (Ceres) and writes "
    "fit.yaml.\n"
    "  --input PATH        .bag (ncs_compensation/AppliedControl messages) or .csv with a header "
    "line\n"
    "  --topic T           bag topic (default: the AppliedControl topic ending in "
    "compensated/actuator/applied,\n"
    "                      else the only AppliedControl topic)\n"
    "  --column NAME       CSV column with the ages (default age); a column k, if present, marks "
    "gaps\n"
    "  --states SPEC       states, e.g. 1-3 or 0,1,2,3 (default: the observed range min..max);\n"
    "                      ages above the top state are kept as censored observations of the top "
    "state\n"
    "  --structure S       free (default) | age: P(i,j) = 0 for j > i+1 (an age grows by at most "
    "1)\n"
    "  --prior ALPHA       pseudo-count per allowed entry: symmetric Dirichlet(ALPHA+1) posterior "
    "mode (default 0)\n"
    "  --confidence C      two-sided level of the Wald intervals, in (0, 1) (default 0.95)\n"
    "  --output FILE       fit.yaml to write (default fit.yaml)\n"
    "  --k-range MIN:MAX   fit only samples with MIN <= k <= MAX (e.g. 0:199, the logged rows of a "
    "run\n"
    "                      without warm-up); the others are skipped and counted (default: all)\n"
    "  --progress          show the progress bar even when stderr is not a terminal\n"
    "exit codes: 0 ok, 2 usage, 3 config, 4 missing/unreadable input or unwritable output,\n"
    "  5 internal, 7 out of memory, 10 not a bag,\n"
    "  11 unindexed bag (rosbag reindex), 12 truncated bag, 13 wrong message type or md5, 14 no "
    "matching\n"
    "  topic/column (or several candidates), 15 empty input, 16 negative age, 17 non-integer or "
    "NaN value,\n"
    "  18 malformed CSV line or k not increasing, 19 --states excludes observed ages, 20 a "
    "transition the\n"
    "  --structure forbids, 21 the solver did not converge or the data do not identify the chain\n";

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool looksLikeBag(const std::string& path) {
  if (endsWith(path, ".bag") || endsWith(path, ".bag.active")) return true;
  if (endsWith(path, ".csv")) return false;
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 7);
  return std::string(magic, 7) == "#ROSBAG";
}

// A bar on stderr, redrawn in place; only where someone watches (a terminal) or when asked.
class ProgressBar {
 public:
  ProgressBar(bool enabled, const char* what) : enabled_(enabled), what_(what) {}
  ~ProgressBar() { finish(); }
  void update(double fraction) {
    if (!enabled_) return;
    const int width = 40, filled = static_cast<int>(fraction * width + 0.5);
    const int percent = static_cast<int>(fraction * 100 + 0.5);
    if (percent == last_percent_) return;
    last_percent_ = percent;
    std::fprintf(stderr, "\r%s [%s%s] %3d%%", what_,
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(width - filled), ' ').c_str(), percent);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  bool enabled_;
  const char* what_;
  int last_percent_ = -1;
  bool drawn_ = false;
};

bool bigFile(const std::string& path) {
  struct stat info {};
  return ::stat(path.c_str(), &info) == 0 && info.st_size >= (16 << 20);
}

int run(const CliArgs& args, const BagAgeReader& read_bag) {
  if (args.has("help")) {
    std::cout << kUsage;
    return kExitOk;
  }
  if (!args.positional().empty())
    throw UsageError("unexpected argument '" + args.positional().front() + "'");
  MarkovFitOptions options;
  const std::string input = args.require("input");
  if (args.has("states")) {
    const std::string spec = args.get("states", "");
    requireFitStatesWithinBound("--states", "'" + spec + "'", integerSetSize(spec, "--states"));
    options.states = parseIntegerSet(spec, "--states");
  }
  options.structure = parseChainStructure(args.get("structure", "free"), "--structure");
  options.prior_alpha = args.getDouble("prior", 0.0);
  if (options.prior_alpha < 0.0)
    throw UsageError("--prior: value '" + args.get("prior", "") + "' must be >= 0");
  options.confidence = args.getDouble("confidence", 0.95);
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw UsageError("--confidence: value '" + args.get("confidence", "") +
                     "' must be in (0, 1), e.g. 0.95");
  }
  const std::string output = args.get("output", "fit.yaml");
  KRange k_range;
  if (args.has("k-range")) {
    const std::string spec = args.get("k-range", "");
    const size_t colon = spec.find(':');
    int64_t lo = 0, hi = 0;
    if (colon == std::string::npos || !parseInt64(spec.data(), spec.data() + colon, &lo) ||
        !parseInt64(spec.data() + colon + 1, spec.data() + spec.size(), &hi) || hi < lo) {
      throw UsageError("--k-range: value '" + spec +
                       "' must be MIN:MAX with integers MIN <= MAX, e.g. 0:199");
    }
    k_range.min_k = lo;
    k_range.max_k = hi;
  }

  requireReadableFile(input);
  const bool bag = looksLikeBag(input);
  if (bag && args.has("column"))
    throw UsageError("--column applies to CSV input; " + input + " is a bag (use --topic)");
  if (!bag && args.has("topic"))
    throw UsageError("--topic applies to bags; " + input + " is read as CSV (use --column)");
  FitSource source{input, bag ? "bag" : "csv", "", false};
  ProgressBar bar(args.has("progress") || (isatty(STDERR_FILENO) && bigFile(input)), "reading");
  const ProgressCallback progress = [&bar](double f) { bar.update(f); };

  AgeTally tally;
  if (bag) {
    BagAges ages = read_bag(input, args.get("topic", ""), k_range, progress);
    tally = std::move(ages.tally);
    source.field = ages.topic;
  } else {
    CsvAgeOptions csv;
    csv.column = args.get("column", "age");
    csv.progress = progress;
    csv.k_range = k_range;
    tally = readAgeCsv(input, csv);
    source.field = csv.column;
  }
  source.k_marks_gaps = tally.k_marks_gaps;
  bar.finish();

  const TransitionStatistics stats = summarize(tally, options);
  const MarkovFitResult result = fitMarkovChain(stats, options);
  std::cout << fitTable(source, stats, options, result);
  writeFitYaml(output, source, stats, options, result);
  std::cout << "wrote " << output << "\n";
  return kExitOk;
}

}  // namespace

const char* fitDelayChainUsage() {
  return kUsage;
}

int runFitDelayChain(int argc, char** argv, const BagAgeReader& read_bag) {
  const auto body = [&read_bag](int count, char** values) {
    return run(CliArgs(count, values,
                       {"input", "topic", "column", "states", "structure", "prior", "confidence",
                        "output", "k-range"},
                       {"progress", "help"}),
               read_bag);
  };
  return runTool(argc, argv, "fit_delay_chain", kUsage, body,
                 [](const std::exception& e, std::ostream& err) {
                   if (!dynamic_cast<const MarkovFitError*>(&e)) return -1;
                   err << "fit_delay_chain: fit failed: " << e.what() << "\n";
                   return static_cast<int>(kExitFitFailed);
                 });
}

}  // namespace ncs
