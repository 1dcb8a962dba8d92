#!/usr/bin/env bash
# libFuzzer harnesses (tests/fuzz): builds them with clang (ASan+UBSan), then runs each for a
# fixed number of inputs from the committed seed corpus. A crash, a sanitizer report or an
# exception other than ConfigError fails the case; the reproducer is kept in the work dir.
# Usage: test_fuzz.sh JUNIT_XML BUILD_DIR DEVEL_INCLUDE_DIR [RUNS]
set -u
xml="$1" out="$2" devel_inc="$3" runs="${4:-20000}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
fuzz="$here/../fuzz"
JUNIT_SUITE=fuzz
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
work="$out/work"
rm -rf "$work"; mkdir -p "$work"
check build_fuzzers bash -c "'$fuzz/build_fuzzers.sh' '$out' '$devel_inc' > '$out/build.log' 2>&1 || { tail -20 '$out/build.log'; exit 1; }"
run() {  # harness, corpus dirs...
  local h="$1"; shift
  # A scratch copy of the seeds: libFuzzer adds what it finds to the first corpus dir.
  local scratch="$work/corpus_$h"; mkdir -p "$scratch"
  local d; for d in "$@"; do cp "$fuzz/corpus/$d/"* "$scratch/"; done
  check "fuzz_${h}_${runs}_inputs" bash -c "cd '$work' && '$out/fuzz_$h' -runs=$runs -seed=1 -max_len=4096 \
    -artifact_prefix='$work/$h-' '$scratch' > '$work/$h.log' 2>&1 || { grep -E 'ERROR|SUMMARY|runtime error|terminate' '$work/$h.log' | head; exit 1; }"
  grep -E "^Done [0-9]+ runs" "$work/$h.log" || true
}
run packet packet
run csv age_csv trace_csv
run scenario scenario_yaml
write_junit "$xml" fuzz
