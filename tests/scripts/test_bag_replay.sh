#!/usr/bin/env bash
# rosbag round trip: a recorded run of the paper scenario, played back with `rosbag play` into the
# run logger, reproduces the live run's summary.csv and trajectories byte for byte.
# Usage: test_bag_replay.sh JUNIT_XML   (registered with catkin_run_tests_target; needs the
# workspace environment). Writes a JUnit file with one test case per check.
set -u
xml="$1"
work="$(mktemp -d /tmp/ncs_bag_replay.XXXXXX)"
trap 'rm -rf "$work"' EXIT
scenario="$(rospack find ncs_compensation)/config/paper_scenario.yaml"
JUNIT_SUITE=bag_replay
# shellcheck source=junit_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/junit_checks.sh"
# Its own master on a free port, so a master of the user (or another run of this test) is left
# alone.
port="${NCS_TEST_MASTER_PORT:-$(free_port)}"
export ROS_MASTER_URI=http://localhost:$port
mkdir -p "$work/live"  # rosbag record does not create directories
check live_run_records_a_bag bash -c "timeout 180 roslaunch -p $port ncs_launch paper.launch output_dir:='$work/live' \
  sampling_period_s:=0.02 > '$work/live.log' 2>&1 && test -f '$work/live/ncs.bag' && test -f '$work/live/summary.csv'"
check bag_is_indexed bash -c "rosbag info '$work/live/ncs.bag' | grep -q 'ncs_compensation/AppliedControl'"
check replay_writes_results bash -c "timeout 180 roslaunch -p $port ncs_launch replay_bag.launch bag:='$work/live/ncs.bag' \
  output_dir:='$work/replayed' sampling_period_s:=0.02 timeout_s:=60 > '$work/replay.log' 2>&1 && test -f '$work/replayed/summary.csv'"
check summary_csv_identical cmp "$work/live/summary.csv" "$work/replayed/summary.csv"
for v in delay_free uncompensated compensated consistent; do
  check "${v}_trajectory_identical" cmp "$work/live/$v/trajectory.csv" "$work/replayed/$v/trajectory.csv"
  check "${v}_ages_identical" cmp "$work/live/$v/ages.csv" "$work/replayed/$v/ages.csv"
done
write_junit "$xml" bag_replay
