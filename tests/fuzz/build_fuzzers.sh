#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, -fsanitize=fuzzer,address,undefined) into OUT_DIR.
# The core sources they exercise are compiled with the same instrumentation, so coverage guides
# the fuzzer into the validators themselves. Usage: build_fuzzers.sh OUT_DIR DEVEL_INCLUDE_DIR
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SRC="$HERE/../../ncs_compensation/src"
INC="$HERE/../../ncs_compensation/include"
OUT="${1:?usage: build_fuzzers.sh OUT_DIR DEVEL_INCLUDE_DIR}"
DEVEL_INC="${2:?usage: build_fuzzers.sh OUT_DIR DEVEL_INCLUDE_DIR}"
CXX="${FUZZ_CXX:-clang++}"
command -v "$CXX" >/dev/null || { echo "build_fuzzers: $CXX not found (ncs setup installs clang)" >&2; exit 1; }
mkdir -p "$OUT/obj"
FLAGS=(-std=c++17 -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
       -I"$INC" -I"$DEVEL_INC" -I/usr/include/eigen3)
CORE=(loop/actuator_buffer fit/age_log_reader network/delay_trace loop/scenario common/yaml_reader
      model/markov_chain model/plant_model model/setpoint_schedule common/matrix_format
      fit/markov_fit model/predictor fit/transition_statistics cli/cli_args common/stamp_check)
compile() {  # compile SRC_FILE -> obj, only when the source or a header changed
  local src="$1" obj="$OUT/obj/$(basename "${1%.cpp}").o"
  if [ ! -f "$obj" ] || [ -n "$(find "$src" "$INC" "$HERE" -newer "$obj" -name '*.[ch]*' -print -quit)" ]; then
    "$CXX" "${FLAGS[@]}" -c "$src" -o "$obj"
  fi
  echo "$obj"
}
objs=()
for name in "${CORE[@]}"; do
  objs+=("$(compile "$SRC/$name.cpp")")
done
objs+=("$(compile "$SRC/ros/convert/msg_conversions.cpp")")
LIBS=(-lceres -lglog -lyaml-cpp -lrostime -lroscpp_serialization -lcpp_common)
for h in packet csv scenario; do
  "$CXX" "${FLAGS[@]/fuzzer-no-link/fuzzer}" "$HERE/fuzz_$h.cpp" "${objs[@]}" "${LIBS[@]}" -o "$OUT/fuzz_$h"
done
echo "build_fuzzers: built $OUT/fuzz_{packet,csv,scenario}"
