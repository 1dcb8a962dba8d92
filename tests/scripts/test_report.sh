#!/usr/bin/env bash
# ncs report and ncs watch on a recorded run of the paper scenario: `ncs report` turns the bag
# into the same CSV files as the live run, byte for byte (bag_to_results shares RunRecorder with
# run_logger_node), writes summary.md and the PNG plots, also from a bag of an older
# AppliedControl version (as it is, and after `rosbag fix`); `ncs watch` prints one line per
# variant while the bag is played. Usage: test_report.sh JUNIT_XML (catkin_run_tests_target; needs the
# workspace environment). One JUnit test case per check.
set -u
xml="$1"
root="$(cd -P "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"  # -P: catkin_ws/src/tests is a symlink
work="$(mktemp -d /tmp/ncs_report.XXXXXX)"
core_pid=""
trap '[ -n "$core_pid" ] && kill "$core_pid" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
scenario="$(rospack find ncs_compensation)/config/paper_scenario.yaml"
JUNIT_SUITE=report
# shellcheck source=junit_checks.sh
source "$(dirname "${BASH_SOURCE[0]}")/junit_checks.sh"
# Its own master on a free port, so a master of the user (or another run of this test) is left
# alone.
port="${NCS_TEST_MASTER_PORT:-$(free_port)}"
export ROS_MASTER_URI=http://localhost:$port
mkdir -p "$work/live"
check live_run_records_a_bag bash -c "timeout 180 roslaunch -p $port ncs_launch paper.launch output_dir:='$work/live' \
  sampling_period_s:=0.02 > '$work/live.log' 2>&1 && test -f '$work/live/ncs.bag'"
cp "$scenario" "$work/live/scenario.yaml"
check report_runs bash -c "'$root/launch_scripts/ncs' report --no-build '$work/live' > '$work/report.log' 2>&1"
check bag_to_results_shows_progress grep -q "bag_to_results: .* messages (100 %)" "$work/report.log"
files=(summary.csv loops.csv)
for v in delay_free uncompensated compensated consistent; do
  files+=("$v/trajectory.csv" "$v/steps.csv" "$v/ages.csv" "$v/proxy_events.csv" "$v/receipts.csv")
done
for f in "${files[@]}"; do
  check "identical_${f//\//_}" cmp "$work/live/$f" "$work/live/report/$f"
done
for png in x1 x2 y1 ages proxy_delays transition_matrix; do
  check "plot_${png}_is_png" bash -c "head -c 4 '$work/live/report/$png.png' | grep -qa PNG"
  check "summary_md_embeds_${png}" grep -q "]($png.png)" "$work/live/report/summary.md"
done
check summary_md_has_metrics grep -q "^| compensated |" "$work/live/report/summary.md"
check summary_md_has_fit grep -q "^| 1 | 2 |" "$work/live/report/summary.md"
# A second report of the same bag gives the same files again.
check report_is_repeatable bash -c "'$root/launch_scripts/ncs' report --no-build '$work/live/ncs.bag' \
  --out '$work/again' > /dev/null 2>&1 && for f in ${files[*]}; do cmp '$work/live/report/'\$f '$work/again/'\$f || exit 1; done"
# A bag of an older run: the same bag with AppliedControl in version 1 (before `fallback`; its
# definition from the migration rule). ncs report reads it as it is (bag_to_results and the fit:
# the same CSVs), and `rosbag fix` with the rule upgrades it to version 2 (the same CSVs again).
rule="$(rospack find ncs_compensation)/migration_rules/AppliedControl.bmr"
check version_one_bag_written bash -c "/usr/bin/python3 - '$work/live/ncs.bag' '$work/v1.bag' '$rule' <<'PY'
import re, sys, genpy.dynamic, rosbag
text = re.search(r'old_full_text = \"\"\"\n(.*?)\"\"\"', open(sys.argv[3]).read(), re.S).group(1)
V1 = genpy.dynamic.generate_dynamic('ncs_compensation/AppliedControl', text)['ncs_compensation/AppliedControl']
assert V1._md5sum == '4a33a2adec45329ad61ecf413cd8aba1', V1._md5sum
with rosbag.Bag(sys.argv[1]) as bag, rosbag.Bag(sys.argv[2], 'w') as out:
    for topic, m, t in bag.read_messages():
        if m._type == 'ncs_compensation/AppliedControl':
            m = V1(**{f: getattr(m, f) for f in V1.__slots__})
        out.write(topic, m, t)
PY"
check report_of_version_one_bag bash -c "'$root/launch_scripts/ncs' report --no-build '$work/v1.bag' \
  --out '$work/v1' > '$work/v1.log' 2>&1 && for f in ${files[*]}; do cmp '$work/live/report/'\$f '$work/v1/'\$f || exit 1; done && \
  grep -q '^| 1 | 2 |' '$work/v1/summary.md'"
check rosbag_fix_upgrades_version_one bash -c "rosbag fix '$work/v1.bag' '$work/fixed.bag' '$rule' > '$work/fix.log' 2>&1 && \
  rosbag info '$work/fixed.bag' | grep -v 4a33a2adec45329ad61ecf413cd8aba1 | grep -q 'ncs_compensation/AppliedControl \[' && \
  '$root/launch_scripts/ncs' report --no-build '$work/fixed.bag' --out '$work/fixed' > /dev/null 2>&1 && \
  for f in ${files[*]}; do cmp '$work/live/report/'\$f '$work/fixed/'\$f || exit 1; done"
# Loops by name: the bag's /compensated and /uncompensated topics moved to /lab/robot1/... and
# /lab/robot2/...; `ncs report --loop NS:ROLE` writes each loop under its namespace, the same bytes.
check named_loops_bag bash -c "/usr/bin/python3 - '$work/live/ncs.bag' '$work/named.bag' <<'PY'
import sys, rosbag
moves = {'/compensated/': '/lab/robot1/', '/uncompensated/': '/lab/robot2/'}
with rosbag.Bag(sys.argv[1]) as bag, rosbag.Bag(sys.argv[2], 'w') as out:
    for topic, m, t in bag.read_messages(raw=True):
        for old, new in moves.items():
            if topic.startswith(old):
                out.write(new + topic[len(old):], m, t, raw=True)
PY"
check report_of_named_loops bash -c "'$root/launch_scripts/ncs' report --no-build '$work/named.bag' --out '$work/named' \
  --loop lab/robot1:compensated --loop lab/robot2:uncompensated > '$work/named.log' 2>&1"
for f in trajectory.csv steps.csv ages.csv proxy_events.csv receipts.csv; do
  check "named_loop_identical_${f%.csv}" bash -c "cmp '$work/live/compensated/$f' '$work/named/lab/robot1/$f' && \
    cmp '$work/live/uncompensated/$f' '$work/named/lab/robot2/$f'"
done
check named_loops_in_summary bash -c "cut -d, -f1 '$work/named/summary.csv' | tr '\n' ' ' | grep -qx 'variant lab/robot1 lab/robot2 ' && \
  grep -qx 'lab/robot1,compensated' '$work/named/loops.csv' && grep -q '^| lab/robot2 |' '$work/named/summary.md' && \
  head -c 4 '$work/named/ages.png' | grep -qa PNG"
check bag_to_results_rejects_a_bad_loop bash -c "'${NCS_DEVEL:-$root/catkin_ws/devel}/lib/ncs_compensation/bag_to_results' \
  --bag '$work/named.bag' --output '$work/y' --loop lab/robot1:lab > '$work/bad_loop.log' 2>&1; test \$? -eq 3 && \
  grep -q 'lab/robot1:lab' '$work/bad_loop.log'"
# A results directory without a bag (e.g. the offline simulator's, which has no ages.csv).
mkdir -p "$work/csv_only"
cp -r "$work/live/summary.csv" "$work/live/delay_free" "$work/live/uncompensated" "$work/live/compensated" \
  "$work/live/consistent" "$work/csv_only/"
rm -f "$work/csv_only"/*/ages.csv
check report_of_csvs_without_bag bash -c "'$root/launch_scripts/ncs' report --no-build '$work/csv_only' > /dev/null 2>&1 && \
  grep -q '^From trajectory.csv' '$work/csv_only/report/summary.md' && grep -q '^No fit' '$work/csv_only/report/summary.md' && \
  head -c 4 '$work/csv_only/report/y1.png' | grep -qa PNG"
check missing_path_is_an_error bash -c "out=\$('$root/launch_scripts/ncs' report --no-build '$work/nothing' 2>&1); \
  test \$? -ne 0 && echo \"\$out\" | grep -q 'neither a results directory nor a bag'"
echo no > "$work/not.bag"
check bag_to_results_rejects_a_non_bag bash -c "'${NCS_DEVEL:-$root/catkin_ws/devel}/lib/ncs_compensation/bag_to_results' \
  --bag '$work/not.bag' --output '$work/x' > '$work/not_bag.log' 2>&1; test \$? -eq 4 && grep -q 'not.bag' '$work/not_bag.log'"

# ncs watch while the bag is played: the last line of each variant shows the final instant.
roscore -p $port > "$work/roscore.log" 2>&1 &
core_pid=$!
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
# --count bounds it (60 s) should the interrupt below be lost.
"$root/launch_scripts/ncs" watch --plain --refresh 5 --count 300 --scenario "$scenario" > "$work/watch.log" 2>&1 &
watch_pid=$!
sleep 2
rosbag play --quiet "$work/live/ncs.bag" > /dev/null 2>&1
sleep 1
kill -INT "$watch_pid" 2>/dev/null
wait "$watch_pid"
check watch_prints_a_line_per_variant bash -c "for v in delay_free uncompensated compensated consistent; do \
  grep -q \"^\$v \" '$work/watch.log' || exit 1; done"
# The final instant k = N, with the deadline misses the run logger counted (summary.csv, last column).
check watch_sees_the_final_instant bash -c "for v in delay_free uncompensated compensated consistent; do \
  misses=\$(grep \"^\$v,\" '$work/live/summary.csv' | awk -F, '{print \$NF}'); \
  tail -4 '$work/watch.log' | grep \"^\$v \" | grep -q \"k=200 .*deadline_misses=\$misses\\\$\" || \
    { tail -4 '$work/watch.log'; exit 1; }; done"
check watch_shows_the_compensated_age bash -c "tail -4 '$work/watch.log' | grep '^compensated ' | grep -Eq 'age=[0-9]+ '"
kill "$core_pid" 2>/dev/null; wait "$core_pid" 2>/dev/null; core_pid=""

write_junit "$xml" report
