# Shared by every ncs command (sourced by launch_scripts/ncs): paths, messages, exit codes and
# the environment of the devel space.

WS="$ROOT/catkin_ws"
# The devel space the tools and nodes run from; `ncs test --sanitize` points it at devel_sanitize.
DEVEL="${NCS_DEVEL:-$WS/devel}"
PKG="$ROOT/ncs_compensation"
# Debian's ROS tools run under Debian's python; the machine's default python3 may be another one.
PY=/usr/bin/python3

log() { echo "ncs: $*" >&2; }
# Exit codes (docs/testing.md "Exit codes"): 0 done, 1 a step failed (setup, build, run, test,
# replay, report), 2 usage (die_usage), 4 a given file or directory is missing (die_io); ncs fit,
# ncs stability and the other tool pass-throughs exit with the tool's own code.
die() { echo "ncs: error: $*" >&2; exit 1; }
die_usage() { echo "ncs: error: $*" >&2; exit 2; }
die_io() { echo "ncs: error: $*" >&2; exit 4; }

ros_env() { ros_env_of "$DEVEL"; }
ros_env_of() {
  set +u
  # shellcheck disable=SC1091
  source "$1/setup.bash"
  set -u
}

# What every command that runs the project's programs does first: the missing packages, the
# build, and the devel space's environment.
prepare() {
  cmd_setup
  cmd_build
  ros_env
}

# scenario_values FILE KEY...: the values of dotted KEYs (e.g. controller.m steps) of a scenario,
# on one line.
scenario_values() {
  "$PY" "$ROOT/launch_scripts/scripts/scenario_values.py" "$@" ||
    die "cannot read ${*:2} from $1"
}
