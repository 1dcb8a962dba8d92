#!/usr/bin/env bash
# The install space on its own (docs/testing.md "Install space"): the workspace's install step
# into a temporary prefix, then, in a clean environment (env -i: PATH, HOME and the prefix's
# setup.bash only) from a directory outside the source tree, `roslaunch ncs_launch paper.launch`
# on a short scenario and `rosrun ncs_compensation fit_delay_chain` on its trajectory.
# Usage: test_install_space.sh JUNIT_XML BUILD_DIR (catkin_run_tests_target; the workspace built).
set -u
xml="$1" build="$2"
here="$(cd -P "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd -P "$here/../.." && pwd)"
work="$(mktemp -d /tmp/ncs_install.XXXXXX)"
trap 'rm -rf "$work"' EXIT
JUNIT_SUITE=install_space
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
# Its own master on a free port: another master (or another run of this test) is left alone.
port="${NCS_INSTALL_TEST_PORT:-$(free_port)}"

# The install step of the built workspace (what `catkin_make install` runs after building), staged
# with DESTDIR and moved to the temporary prefix: the install space must not depend on its path.
configured="$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")"
prefix="$work/prefix"
check install bash -c "DESTDIR='$work/stage' cmake --install '$build' > '$work/install.log' 2>&1 &&
  mv '$work/stage$configured' '$prefix' || { tail -20 '$work/install.log'; exit 1; }"

# A clean shell: nothing of the caller's environment, the install's setup.bash, outside the tree.
mkdir -p "$work/home" "$work/cwd"
clean() {  # command (a bash -c string run in the clean environment)
  env -i PATH=/usr/local/bin:/usr/bin:/bin HOME="$work/home" bash -c \
    "cd '$work/cwd' && source '$prefix/setup.bash' && export ROS_MASTER_URI=http://localhost:$port && $1"
}
check packages_resolve_into_the_prefix clean "
  for p in ncs_compensation ncs_plant ncs_launch; do
    [ \"\$(rospack find \$p)\" = '$prefix/share/'\$p ] || { echo \"\$p: \$(rospack find \$p)\"; exit 1; }
  done
  for v in ROS_PACKAGE_PATH LD_LIBRARY_PATH PATH CMAKE_PREFIX_PATH PYTHONPATH; do
    case \":\${!v}:\" in *'$src'*) echo \"\$v names the source tree: \${!v}\"; exit 1 ;; esac
  done"
# The paper scenario, 20 steps: a run of well under a minute.
sed 's/^steps: 200$/steps: 20/' "$prefix/share/ncs_compensation/config/paper_scenario.yaml" > "$work/short.yaml"
check short_scenario grep -q '^steps: 20$' "$work/short.yaml"
check paper_launch_runs clean "timeout 90 roslaunch -p $port ncs_launch paper.launch scenario:='$work/short.yaml' \
  output_dir:='$work/run' record:=false sampling_period_s:=0.02 > '$work/launch.log' 2>&1 ||
  { tail -20 '$work/launch.log'; exit 1; }"
for v in delay_free uncompensated compensated consistent; do
  check "${v}_trajectory_has_20_rows" bash -c "[ \$(wc -l < '$work/run/$v/trajectory.csv') -eq 21 ]"
done
check summary_written test -s "$work/run/summary.csv"
check fit_delay_chain_runs clean "rosrun ncs_compensation fit_delay_chain --input '$work/run/compensated/trajectory.csv' \
  --output '$work/fit.yaml' > '$work/fit.log' 2>&1 || { tail -20 '$work/fit.log'; exit 1; }"
check fit_yaml_has_the_chain grep -q '^transition_matrix:' "$work/fit.yaml"
write_junit "$xml" install_space
