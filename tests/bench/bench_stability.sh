#!/usr/bin/env bash
# Benchmark (prints, asserts nothing): check_stability's analysis (exact mean-square test + one
# CSDP solve of the LMI (18) margin) with the current methods (--lmi-form compact, --ms-method
# krylov) against the reference ones (--lmi-form reference, --ms-method dense), same run:
#   tests/bench/bench_stability.sh [--max-m M] [--max-m-old M] [--gamma-max-m M] [--timeout S]
#   --max-m M        table 1 runs m = 1..M on the paper plant (default 10)
#   --max-m-old M    the reference methods only up to m = M (default 6; m = 6 takes ~1 min)
#   --gamma-max-m M  also the robustness margin gamma (bisection, 13 solves) up to m = M (default 3)
#   --timeout S      CSDP timeout per solve in seconds (default 600); a timed-out case prints "-"
# Table 1: paper plant (n = 2), K = [10.3 3.38]; for m != 3 the delay chain over ages 1..m has
# row i uniform over the reachable ages 1..min(i+1, m) (the paper's P^r is for m = 3 only).
# Table 2: m = 2, n = 2..6: random plants (seeded), A with spectral radius 1.05, K by discrete LQR
# (Q = I, R = 1), D = 0.1 I, E1 = 0.1 * random, E2 = 0.1 * random, the m = 2 chain above.
# Seconds are the tool's analysis_time_s (mean-square test + LMI solve, isolated CSDP child
# included, Monte Carlo reduced to 1 path x 1 step); d_rho = |rho_new - rho_old|.
# Needs a built workspace (./launch_scripts/ncs build).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TOOL="$ROOT/catkin_ws/devel/lib/ncs_compensation/check_stability"
PAPER="$ROOT/ncs_compensation/config/paper_scenario.yaml"
MAX_M=10 MAX_M_OLD=6 GAMMA_M=3 TIMEOUT=600
while [ $# -gt 0 ]; do
  case "$1" in
    --max-m) MAX_M="$2"; shift 2 ;;
    --max-m-old) MAX_M_OLD="$2"; shift 2 ;;
    --gamma-max-m) GAMMA_M="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    *) echo "bench_stability: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$TOOL" ] || { echo "bench_stability: build first (./launch_scripts/ncs build)" >&2; exit 1; }
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

make_scenario() {  # make_scenario OUT M N SEED
  /usr/bin/python3 - "$PAPER" "$@" <<'PY'
import sys, yaml
import numpy as np
src, dst, m, n, seed = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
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
yaml.safe_dump(s, open(dst, "w"))
PY
}

key() { sed -n "s/^$1: //p;s/^  $1: //p" "$2" | head -1; }

run() {  # run SCENARIO OUT FORM METHOD GAMMA(0/1) -> prints "seconds rho status vars gamma" or "-"
  # (seconds and status from a solve without the gamma bisection; gamma from a second run)
  local args=(--scenario "$1" --mc-paths 1 --mc-steps 1 --lmi-form "$3" --ms-method "$4"
              --solver-timeout "$TIMEOUT" --output "$2")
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

table() {  # table LABEL M N SEED OLD(0/1) GAMMA(0/1)
  local sc="$WORK/s.yaml" new old
  make_scenario "$sc" "$2" "$3" "$4"
  read -r tn rn sn vn gn <<<"$(run "$sc" "$WORK/new.yaml" compact krylov "$6")"
  to=- ro=- so=- vo=- go=-
  [ "$5" = 1 ] && read -r to ro so vo go <<<"$(run "$sc" "$WORK/old.yaml" reference dense "$6")"
  local drho=- dg=-
  [ "$ro" != - ] && [ "$rn" != - ] && drho="$(/usr/bin/python3 -c "print('%.1e' % abs($rn - $ro))")"
  [ "$go" != - ] && [ "$go" != "~" ] && [ "$gn" != - ] && [ "$gn" != "~" ] && dg="$(/usr/bin/python3 -c "print('%.1e' % abs($gn - $go))")"
  [ "$gn" = "~" ] && gn=none
  [ "$go" = "~" ] && go=none
  printf "| %3s | %2d | %2d | %3d | %5s | %5s | %8s | %8s | %9s | %8s | %-10s | %-10s | %8s | %8s | %7s |\n" \
    "$1" "$2" "$3" $(($3 * ($2 + 1))) "$vn" "$vo" "$tn" "$to" "$rn" "$drho" "$sn" "$so" "$gn" "$go" "$dg"
}

echo "check_stability analysis time, new (compact LMI, Krylov MS) vs old (reference LMI (18), dense MS)"
echo "($(nproc) cores, $(uname -m), CSDP timeout ${TIMEOUT} s; '-' = not run or failed;"
echo " gamma none = (18) not feasible even at gamma = 0)"
echo "command: tests/bench/bench_stability.sh --max-m $MAX_M --max-m-old $MAX_M_OLD --gamma-max-m $GAMMA_M --timeout $TIMEOUT"
echo
echo "| case | m | n | N | vars new | vars old | new s | old s | rho | d_rho | LMI new | LMI old | gamma new | gamma old | d_gamma |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for m in $(seq 1 "$MAX_M"); do
  table paper "$m" 2 0 $((m <= MAX_M_OLD)) $((m <= GAMMA_M))
done
for n in 2 3 4 5 6; do
  table rnd 2 "$n" "$n" 1 1
done
