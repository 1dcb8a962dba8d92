#!/usr/bin/env bash
# Benchmark of fit_delay_chain (prints figures, asserts nothing; docs/fit.md).
#   tests/bench/bench_fit.sh [--install-r] [--sizes "1000000 10000000"]
# For each size: a seeded age log of the paper chain as CSV in /tmp/ncs_bench_fit, fit_delay_chain
# under /usr/bin/time -v (wall time, peak RSS), and, when R's markovchain is installed (Debian
# r-cran-markovchain; --install-r installs it), markovchain::markovchainFit on the same data in the
# same run: its time, the time ratio and max |dP| between the two estimates. A last row fits the
# largest size with 30 % of the samples removed (gaps; R has no counterpart).
set -euo pipefail

ROOT="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
WS="$ROOT/catkin_ws"
TMP=/tmp/ncs_bench_fit
SIZES="1000000 10000000"
INSTALL_R=0
while [ $# -gt 0 ]; do
  case "$1" in
    --install-r) INSTALL_R=1; shift ;;
    --sizes) SIZES="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "bench_fit: unknown option '$1'" >&2; exit 2 ;;
  esac
done

if [ "$INSTALL_R" = 1 ] && ! dpkg-query -W -f='${Status}' r-cran-markovchain 2>/dev/null | grep -q "install ok installed"; then
  echo "bench_fit: installing r-cran-markovchain" >&2
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends r-cran-markovchain >/dev/null
fi
HAVE_R=0
command -v Rscript >/dev/null && Rscript -e 'suppressMessages(library(markovchain))' >/dev/null 2>&1 && HAVE_R=1

"$ROOT/launch_scripts/ncs" build
# shellcheck disable=SC1091
set +u; source "$WS/devel/setup.bash"; set -u
FIT="$WS/devel/lib/ncs_compensation/fit_delay_chain"
GEN="$WS/devel/lib/ncs_tests/generate_ages"
SCENARIO="$ROOT/ncs_compensation/config/paper_scenario.yaml"
mkdir -p "$TMP"

# "seconds peak_MiB" from a /usr/bin/time -v log
measure() {
  awk -F': ' '/Elapsed \(wall clock\)/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i] }
              /Maximum resident set size/ { m = $2 / 1024 }
              END { printf "%.2f %.0f\n", s, m }' "$1"
}

max_diff() {  # max |dP| between fit.yaml and R's matrix CSV
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, yaml
ours = yaml.safe_load(open(sys.argv[1]))["transition_matrix"]
theirs = [[float(v) for v in line.split(",")] for line in open(sys.argv[2]) if line.strip()]
print("%.1e" % max(abs(a - b) for ra, rb in zip(ours, theirs) for a, b in zip(ra, rb)))
PY
}

echo
echo "fit_delay_chain benchmark, $(nproc) cores, $(date -u +%Y-%m-%d), paper chain, seed 1"
[ "$HAVE_R" = 1 ] || echo "(R's markovchain not installed: run with --install-r to compare)"
printf "| %-22s | %-12s | %-12s | %-10s | %-9s | %-10s | %-11s | %-15s | %-8s |\n" "input" "ncs wall (s)" \
  "ncs peak MiB" "R read (s)" "R fit (s)" "R peak MiB" "R fit / ncs" "R read+fit / ncs" "max |dP|"
printf "|%s|%s|%s|%s|%s|%s|%s|%s|%s|\n" "------------------------" "--------------" "--------------" \
  "------------" "-----------" "------------" "-------------" "-----------------" "----------"
run_row() {
  local label="$1" csv="$2" with_r="$3"
  # Wall time from the shell's microsecond clock (time -v rounds to 10 ms); peak RSS from time -v.
  local t0=$EPOCHREALTIME
  /usr/bin/time -v "$FIT" --input "$csv" --output "$csv.fit.yaml" >"$csv.fit.log" 2>"$csv.time" ||
    { cat "$csv.time" >&2; echo "bench_fit: fit_delay_chain failed" >&2; exit 1; }
  local t1=$EPOCHREALTIME
  read -r _ peak < <(measure "$csv.time")
  wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')
  local rread="-" rfit="-" rpeak="-" ratio="-" total="-" diff="-"
  if [ "$with_r" = 1 ]; then
    /usr/bin/time -v Rscript "$ROOT/tests/bench/markovchain_fit.R" "$csv" "$csv.R.csv" >"$csv.R.log" 2>"$csv.R.time"
    rread=$(awk '/read_seconds/ { print $2 }' "$csv.R.log")
    rfit=$(awk '/fit_seconds/ { print $2 }' "$csv.R.log")
    read -r _ rpeak < <(measure "$csv.R.time")
    ratio=$(awk -v r="$rfit" -v n="$wall" 'BEGIN { printf "%.1f x", r / n }')
    total=$(awk -v r="$rfit" -v s="$rread" -v n="$wall" 'BEGIN { printf "%.1f x", (r + s) / n }')
    diff=$(max_diff "$csv.fit.yaml" "$csv.R.csv")
  fi
  printf "| %-22s | %-12s | %-12s | %-10s | %-9s | %-10s | %-11s | %-15s | %-8s |\n" \
    "$label" "$wall" "$peak" "$rread" "$rfit" "$rpeak" "$ratio" "$total" "$diff"
}
largest=""
for n in $SIZES; do
  csv="$TMP/ages_$n.csv"
  "$GEN" --scenario "$SCENARIO" --samples "$n" --seed 1 --out "$csv"
  run_row "$n ages (CSV)" "$csv" "$HAVE_R"
  largest="$n"
done
gaps="$TMP/ages_${largest}_gaps.csv"
"$GEN" --scenario "$SCENARIO" --samples "$largest" --seed 1 --drop 0.3 --out "$gaps"
run_row "$largest, 30 % removed" "$gaps" 0
echo
echo "ncs wall: whole fit_delay_chain run (read CSV, Ceres fit, intervals, fit.yaml); R fit: the"
echo "markovchainFit call alone, after R has read the same CSV (R read). Files in $TMP."
