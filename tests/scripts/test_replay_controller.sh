#!/usr/bin/env bash
# Replay into the controller: a recorded run of the paper scenario, its measurements played by
# replay_controller.launch into a fresh controller on the bag's clock (/use_sim_time), gives
# every recorded control packet again, bit for bit (u, s, stamps), none lost, for each loop.
# Usage: test_replay_controller.sh JUNIT_XML   (registered with catkin_run_tests_target; needs the
# workspace environment). Writes a JUnit file with one test case per check.
set -u
xml="$1"
work="$(mktemp -d /tmp/ncs_replay_controller.XXXXXX)"
trap 'rm -rf "$work"' EXIT
JUNIT_SUITE=replay_controller
# shellcheck source=junit_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/junit_checks.sh"
# Its own master on a free port, so a master of the user (or another run of this test) is left
# alone.
port="${NCS_TEST_MASTER_PORT:-$(free_port)}"
export ROS_MASTER_URI="http://localhost:$port"
player="$(rospack find ncs_launch)/scripts/replay_controller.py"
mkdir -p "$work/live"  # rosbag record does not create directories
check live_run_records_a_bag bash -c "timeout 180 roslaunch -p $port ncs_launch paper.launch output_dir:='$work/live' \
  sampling_period_s:=0.02 > '$work/live.log' 2>&1 && test -f '$work/live/ncs.bag'"
# The loop without proxies feeds its controller plant/measurement directly.
for loop in compensated:controller/measurement uncompensated:controller/measurement consistent:controller/measurement \
  delay_free:plant/measurement; do
  ns="${loop%%:*}" topic="${loop#*:}"
  check "${ns}_replayed" bash -c "timeout 120 roslaunch -p $port ncs_launch replay_controller.launch \
    bag:='$work/live/ncs.bag' ns:=$ns measurement_topic:=$topic output:='$work/$ns.bag' \
    sampling_period_s:=0.02 > '$work/$ns.log' 2>&1 && test -f '$work/$ns.bag'"
  check "${ns}_every_packet_bit_for_bit" /usr/bin/python3 "$player" check --recorded "$work/live/ncs.bag" \
    --replayed "$work/$ns.bag" --ns "$ns"
done
# The check can fail: a packet with one u value changed in its last bit is found.
check check_finds_a_changed_bit /usr/bin/python3 - "$work/live/ncs.bag" "$work/changed.bag" "$player" <<'PY'
import subprocess, struct, sys
import rosbag
src, dst, player = sys.argv[1:4]
topic = "/compensated/controller/control"
with rosbag.Bag(src) as bag, rosbag.Bag(dst, "w") as out:
    for i, (_, m, t) in enumerate(bag.read_messages(topics=[topic])):
        if i == 100:
            bits = struct.unpack("<q", struct.pack("<d", m.u[0]))[0] ^ 1
            m.u = (struct.unpack("<d", struct.pack("<q", bits))[0],) + tuple(m.u[1:])
        out.write(topic, m, t)
r = subprocess.run([sys.executable, player, "check", "--recorded", src, "--replayed", dst, "--ns", "compensated"],
                   capture_output=True, text=True)
print(r.stdout)
sys.exit(0 if r.returncode == 1 and "packet 100" in r.stdout else 1)
PY
write_junit "$xml" replay_controller
