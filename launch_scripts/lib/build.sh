# ncs build [--sanitize]: the catkin workspace, and its ASan+UBSan twin (sourced by
# launch_scripts/ncs).

# catkin records CMAKE_PREFIX_PATH in the install space's setup whenever catkin_make re-runs cmake:
# with this workspace's devel space in it, the install space would chain back to the source tree
# (docs/testing.md "Install space"). Every catkin_make of this script runs without it.
catkin_make_ws() {
  local prefix_path
  prefix_path="$(tr ':' '\n' <<<"${CMAKE_PREFIX_PATH:-}" |
    { grep -v -x -e "$WS/devel" -e "$WS/devel_sanitize" || true; } | paste -sd: -)"
  (cd "$WS" && CMAKE_PREFIX_PATH="$prefix_path" catkin_make "$@")
}

cmd_build() {
  local extra=("$@")
  mkdir -p "$WS/src"
  (catkin_make_ws -DPYTHON_EXECUTABLE="$PY" -DCMAKE_BUILD_TYPE=Release \
      -DCATKIN_ENABLE_TESTING=ON "${extra[@]}" -j"$(nproc)" >"$WS/build.log" 2>&1) ||
    { grep -E "error|Error|CMake Error" -A3 "$WS/build.log" | head -60 >&2;
      die "build failed (full log: $WS/build.log)"; }
  log "build ok"
}

# The sanitized workspace (docs/testing.md "Sanitizers"): the same sources built a second time,
# into build_sanitize/devel_sanitize, with ASan+UBSan; the normal build is untouched.
SAN_BUILD="$WS/build_sanitize"
SAN_DEVEL="$WS/devel_sanitize"
# float-cast-overflow (a NaN or out-of-range double cast to an integer) is not part of GCC's
# "undefined" group; it is the class of bug a bad timestamp or delay would trigger.
SAN_FLAGS="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow"
SAN_FLAGS+=" -fno-omit-frame-pointer"
# Every catkin_make call on the sanitize space gets the same arguments: catkin_make re-runs cmake
# when they change and would otherwise fall back to the default devel space. The runtimes are
# linked statically into each executable and not into the shared libraries (-fno-sanitize=all
# at their link; the executable provides the symbols): with GCC's shared libasan + libubsan,
# UBSan ignores log_path and writes its reports to stderr only, where a test script may discard
# them. -g1 (line tables only): a report's stack trace still names every file:line, at a
# fraction of -g's build time. -O1, the optimization ASan is designed for: nothing in this pass
# runs in real time (docs/testing.md "Sanitizers").
SAN_CMAKE=(--build "$SAN_BUILD" -DCATKIN_DEVEL_PREFIX="$SAN_DEVEL" -DPYTHON_EXECUTABLE="$PY"
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG"
  -DCATKIN_ENABLE_TESTING=ON -DCMAKE_CXX_FLAGS="$SAN_FLAGS"
  -DCMAKE_EXE_LINKER_FLAGS="$SAN_FLAGS -static-libasan -static-libubsan"
  -DCMAKE_SHARED_LINKER_FLAGS="-fno-sanitize=all" -DCMAKE_MODULE_LINKER_FLAGS="-fno-sanitize=all")

# The sanitize pass runs the unit and tool tests: the gtest targets that are not rostests
# (run_tests_<package>_gtest_<executable>). The nodes' real-time loops are not run sanitized: under
# ASan's slowdown on two cores they miss deadlines, which says nothing about memory safety, and
# the code they run is the core the unit tests exercise (docs/testing.md "Sanitizers").
sanitized_target() { [[ "$1" =~ ^run_tests_[a-z_]+_gtest_[a-z0-9_]+$ ]] && [[ "$1" != *_rostest_* ]]; }

# The sanitized workspace's configuration and the executables of its tests (the tools the tool
# tests call come with them: add_dependencies). `ncs build --sanitize`, and the first step of
# `ncs test --sanitize`. A failed configuration or build ends the script.
cmd_build_sanitize() {
  mkdir -p "$WS/src"
  # Configure first (catkin_make runs cmake, then `make help`, which builds nothing): the test
  # targets exist once cmake has run. nice: the build may share the machine with real-time tests.
  (cd "$WS" && nice -n 10 catkin_make "${SAN_CMAKE[@]}" help >"$WS/build_sanitize.log" 2>&1) ||
    { grep -E "Error|CMake Error" -A3 "$WS/build_sanitize.log" | head -60 >&2;
      die "sanitize configuration failed (full log: $WS/build_sanitize.log)"; }
  local executables=() t
  while read -r t; do
    sanitized_target "$t" && executables+=("${t##*_gtest_}")
  done < <(leaf_test_targets "$SAN_BUILD")
  [ ${#executables[@]} -gt 0 ] || die "sanitize: no unit or tool test targets in $SAN_BUILD"
  (cd "$WS" && nice -n 10 catkin_make "${SAN_CMAKE[@]}" "${executables[@]}" -j"$(nproc)" \
      >>"$WS/build_sanitize.log" 2>&1) ||
    { grep -E "error|Error" -A3 "$WS/build_sanitize.log" | head -60 >&2;
      die "sanitize build failed (full log: $WS/build_sanitize.log)"; }
  log "sanitize build ok (${#executables[@]} test executables and the tools they run)"
}
