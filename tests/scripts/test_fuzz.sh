#!/usr/bin/env bash
# libFuzzer harnesses (tests/fuzz), built by CMake (target ncs_fuzzers, tests/fuzz/CMakeLists.txt,
# clang with ASan+UBSan): runs each for a fixed number of inputs from the committed seed corpus. A
# crash, a sanitizer report or an exception other than ConfigError fails the case; the reproducer
# is kept in the work dir. Usage: test_fuzz.sh JUNIT_XML FUZZ_BUILD_DIR [RUNS]
set -u
xml="$1" out="$(realpath -m "$2")" runs="${3:-20000}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
fuzz="$here/../fuzz"
JUNIT_SUITE=fuzz
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
work="$out/work"
rm -rf "$work"; mkdir -p "$work"
if [ ! -x "$out/fuzz_packet" ]; then
  skip fuzz_harnesses "not built: clang++ was not found when CMake configured (ncs setup installs clang)"
  write_junit "$xml" fuzz
  exit $?
fi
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
