#!/usr/bin/env bash
# Benchmark (prints, asserts nothing): check_stability's analysis (exact mean-square test + one
# CSDP solve of the LMI (18) margin) with the reduced LMI form (--lmi-form reduced, the default)
# against the compact form it replaced (--lmi-form compact), both with the Krylov mean-square
# test, in the same run; the reference forms ((18) itself, dense operator) on the smallest cases:
#   tests/bench/bench_stability.sh [--max-m M] [--max-m-old M] [--gamma-max-m M] [--timeout S]
#                                  [--sizes-m LIST] [--max-n-old N] [--max-m-ref M]
#   --max-m M        table 1 runs m = 1..M on the paper plant (default 10)
#   --max-m-old M    the compact form only up to m = M (default 8; m = 8 takes ~1 min)
#   --gamma-max-m M  also the robustness margin gamma (bisection, ~13 solves) up to m = M
#                    (default 4)
#   --timeout S      CSDP timeout per solve in seconds (default 600); a timed-out case prints "-"
#   --sizes-m LIST   table 2 runs n = 2..6 at each m of LIST (default "2 4")
#   --max-n-old N    table 2 runs the compact form for m > 2 only up to n = N (default 5)
#   --max-m-ref M    table 3: (18) itself (--lmi-form reference --ms-method dense) against the
#                    reduced form on the paper plant, m = 1..M (default 3)
#   --no-lab         skip table 4 (lab-sized plants: new = the exact test deciding where it can,
#                    old = --always-sdp, today's SDP for every case)
# Table 1: paper plant (n = 2), K = [10.3 3.38]; for m != 3 the delay chain over ages 1..m has
# row i uniform over the reachable ages 1..min(i+1, m) (the paper's P^r is for m = 3 only).
# Table 2: random plants (seeded), A with spectral radius 1.05, K by discrete LQR
# (Q = I, R = 1), D = 0.1 I, E1 = 0.1 * random, E2 = 0.1 * random, the chain above; gamma at
# m = 2 only.
# Table 4: config/double_pendulum_scenario.yaml (n = 6, m = 3, its uncertainty; and with the
# paper's m = 3 chain at m = 5); the random plant of table 2 at n = 12, m = 5 with D, E1, E2 zero
# (and at n = 6, m = 3); new = default, old = --always-sdp; gamma with --gamma-max 8.
# Seconds are the tool's analysis_time_s (mean-square test + LMI solve, isolated CSDP child
# included, Monte Carlo reduced to 1 path x 1 step); ratio = old s / new s; same = equal verdicts
# (and |d_gamma| <= 1e-3 where gamma ran). Timings on a shared machine are noisy: compare the
# ratios within one run.
# Needs a built workspace (./launch_scripts/ncs build).
set -euo pipefail
ROOT="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TOOL="$ROOT/catkin_ws/devel/lib/ncs_compensation/check_stability"
PAPER="$ROOT/ncs_compensation/config/paper_scenario.yaml"
MAX_M=10 MAX_M_OLD=8 GAMMA_M=4 TIMEOUT=600 SIZES_M="2 4" MAX_N_OLD=5 MAX_M_REF=3 LAB=1
EXTRA=()
while [ $# -gt 0 ]; do
  case "$1" in
    --max-m) MAX_M="$2"; shift 2 ;;
    --max-m-old) MAX_M_OLD="$2"; shift 2 ;;
    --gamma-max-m) GAMMA_M="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --sizes-m) SIZES_M="$2"; shift 2 ;;
    --max-n-old) MAX_N_OLD="$2"; shift 2 ;;
    --max-m-ref) MAX_M_REF="$2"; shift 2 ;;
    --no-lab) LAB=0; shift ;;
    *) echo "bench_stability: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$TOOL" ] || { echo "bench_stability: build first (./launch_scripts/ncs build)" >&2; exit 1; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

make_scenario() {  # make_scenario OUT M N SEED [ZERO(0/1) [SOURCE]]: ZERO sets D, E1, E2 to zero
  /usr/bin/python3 - "${6:-$PAPER}" "$@" <<'PY'
import sys, yaml
import numpy as np
src, dst, m, n, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
zero = len(sys.argv) > 6 and sys.argv[6] == "1"
s = yaml.safe_load(open(src))
s["controller"]["m"] = m
s["controller"]["horizon"] = m
s["warmup_steps"] = m + 1
if m != 3 or seed != 0:
    rows = []
    for i in range(1, m + 1):
        top = min(i + 1, m)
        rows.append([1.0 / top if j <= top else 0.0 for j in range(1, m + 1)])
    s["delay"] = {"states": list(range(1, m + 1)), "transition_matrix": rows}
if seed != 0:  # random plant of size n
    rng = np.random.default_rng(seed)
    A = rng.uniform(-1, 1, (n, n))
    A *= 1.05 / max(abs(np.linalg.eigvals(A)))
    B = rng.uniform(-1, 1, (n, 1))
    X = np.eye(n)
    for _ in range(5000):  # discrete Riccati iteration, Q = I, R = 1
        K = np.linalg.solve(1.0 + B.T @ X @ B, B.T @ X @ A)
        X = np.eye(n) + A.T @ X @ (A - B @ K)
    lst = lambda M: [[float(v) for v in r] for r in M]
    s["plant"] = {"A": lst(A), "B": lst(B), "C": lst(np.ones((1, n))), "D": lst(0.1 * np.eye(n)),
                  "E1": lst(0.1 * rng.uniform(-1, 1, (n, n))), "E2": lst(0.1 * rng.uniform(-1, 1, (n, 1)))}
    s["controller"]["K"] = lst(K)
if zero:
    for key in ("D", "E1", "E2"):
        s["plant"][key] = [[0.0] * len(r) for r in s["plant"][key]]
yaml.safe_dump(s, open(dst, "w"))
PY
}

key() { sed -n "s/^$1: //p;s/^  $1: //p" "$2" | head -1; }

run() {  # run SCENARIO OUT FORM METHOD GAMMA(0/1) -> prints "seconds rho status vars gamma" or "-"
  # (seconds and status from a solve without the gamma bisection; gamma from a second run)
  local args=(--scenario "$1" --mc-paths 1 --mc-steps 1 --lmi-form "$3" --ms-method "$4"
              --solver-timeout "$TIMEOUT" --output "$2" "${EXTRA[@]}")
  local gamma=-
  if [ "$5" = 1 ] && "$TOOL" "${args[@]}" --gamma-max 8 >/dev/null 2>"$2.err"; then
    gamma="$(key robustness_gamma "$2")"
  fi
  if "$TOOL" "${args[@]}" --no-robustness >/dev/null 2>"$2.err"; then
    printf "%.3f %.9f %s %s %s\n" "$(key analysis_time_s "$2")" "$(key ms_radius_nominal "$2")" \
      "$(key status "$2")" "$(key variables "$2")" "$gamma"
  else
    echo "- - - - $gamma"
  fi
}

diff_or_dash() {  # diff_or_dash A B -> |A - B|, or "-" unless both are numbers
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
try:
    print('%.1e' % abs(float(sys.argv[1]) - float(sys.argv[2])))
except ValueError:
    print('-')
PY
}

table() {  # table LABEL M N SEED OLD(0/1) GAMMA(0/1) [OLD_FORM OLD_METHOD]
  local sc="$WORK/s.yaml" old_form="${7:-compact}" old_method="${8:-krylov}"
  make_scenario "$sc" "$2" "$3" "$4"
  read -r tn rn sn vn gn <<<"$(run "$sc" "$WORK/new.yaml" reduced krylov "$6")"
  to=- ro=- so=- vo=- go=-
  [ "$5" = 1 ] && read -r to ro so vo go <<<"$(run "$sc" "$WORK/old.yaml" "$old_form" "$old_method" "$6")"
  row "$1" "$2" "$3"
}

# row LABEL M N: one table row from the new run's tn rn sn vn gn and the old run's to ro so vo go
# (time, rho, LMI status, variables, gamma; '-' when not run): the time ratio, the gamma
# difference, and whether both gave the same verdict and gamma (within 1e-3).
row() {
  local ratio=- dg same=-
  [ "$tn" != - ] && [ "$to" != - ] && ratio="$(/usr/bin/python3 -c "print('%.1f' % ($to / max($tn, 1e-3)))")"
  dg="$(diff_or_dash "$gn" "$go")"
  if [ "$sn" != - ] && [ "$so" != - ]; then
    same=yes
    [ "$sn" != "$so" ] && same=NO
    [ "$gn" != "$go" ] && { [ "$dg" = - ] || /usr/bin/python3 -c "import sys; sys.exit($dg <= 1e-3)"; } && same=NO
  fi
  [ "$gn" = "~" ] && gn=none
  [ "$go" = "~" ] && go=none
  printf "| %4s | %2d | %2d | %3d | %5s | %5s | %8s | %8s | %6s | %9s | %-10s | %-10s | %8s | %8s | %7s | %4s |\n" \
    "$1" "$2" "$3" $(($3 * ($2 + 1))) "$vn" "$vo" "$tn" "$to" "$ratio" "$rn" "$sn" "$so" "$gn" "$go" "$dg" "$same"
}

header() {
  echo "| case | m | n | N | vars new | vars old | new s | old s | ratio | rho | LMI new | LMI old | gamma new | gamma old | d_gamma | same |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
}

echo "check_stability analysis time, new (reduced LMI form) vs old (compact LMI form), Krylov MS"
echo "($(nproc) cores, $(uname -m), CSDP timeout ${TIMEOUT} s, load $(uptime | sed 's/.*load average: //');"
echo " '-' = not run or failed; gamma none = (18) not feasible even at gamma = 0)"
echo "command: tests/bench/bench_stability.sh --max-m $MAX_M --max-m-old $MAX_M_OLD --gamma-max-m $GAMMA_M --timeout $TIMEOUT --sizes-m '$SIZES_M' --max-n-old $MAX_N_OLD --max-m-ref $MAX_M_REF"
echo
echo "Table 1: paper plant, m = 1..$MAX_M"
echo
header
for m in $(seq 1 "$MAX_M"); do
  table paper "$m" 2 0 $((m <= MAX_M_OLD)) $((m <= GAMMA_M))
done
for m in $SIZES_M; do
  echo
  echo "Table 2: random plants, n = 2..6, m = $m"
  echo
  header
  for n in 2 3 4 5 6; do
    table rnd "$m" "$n" "$n" $((n <= MAX_N_OLD || m <= 2)) $((m == 2))
  done
done
if [ "$MAX_M_REF" -ge 1 ]; then
  echo
  echo "Table 3: reduced form (new) vs (18) itself with the dense mean-square operator (old)"
  echo
  header
  for m in $(seq 1 "$MAX_M_REF"); do
    table ref "$m" 2 0 1 $((m <= GAMMA_M)) reference dense
  done
fi
if [ "$LAB" = 1 ]; then
  echo
  echo "Table 4: lab-sized plants, new (the exact mean-square test decides (18) where it can:"
  echo "no uncertainty reaching the loop, or rho(T) >= 1) vs old (--always-sdp: the SDP every time)"
  echo
  header
  lab() {  # lab LABEL M N SEED ZERO SOURCE GAMMA(0/1)
    local sc="$WORK/lab.yaml"
    make_scenario "$sc" "$2" "$3" "$4" "$5" "$6"
    EXTRA=()
    read -r tn rn sn vn gn <<<"$(run "$sc" "$WORK/new.yaml" reduced krylov "$7")"
    EXTRA=(--always-sdp)
    read -r to ro so vo go <<<"$(run "$sc" "$WORK/old.yaml" reduced krylov "$7")"
    EXTRA=()
    row "$1" "$2" "$3"
  }
  DIP="$ROOT/ncs_compensation/config/double_pendulum_scenario.yaml"
  lab dip 3 6 0 0 "$DIP" 1
  lab dip0 3 6 0 1 "$DIP" 1
  lab rnd0 3 6 6 1 "$PAPER" 1
  lab rnd0 5 12 12 1 "$PAPER" 1
fi
