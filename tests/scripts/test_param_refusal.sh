#!/usr/bin/env bash
# Every node and tool refuses an invalid configuration with a message naming the parameter, the
# value and the rule, and exits 3 (kExitConfig); under /use_sim_time without /clock a node waits
# and publishes nothing. Usage: test_param_refusal.sh JUNIT_XML (needs the workspace environment).
set -u
xml="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=param_refusal
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
work="$(mktemp -d /tmp/ncs_param_refusal.XXXXXX)"
pkg="$(rospack find ncs_compensation)"
bin="$(catkin_find --first-only --libexec ncs_compensation 2>/dev/null || echo)"
[ -d "$bin" ] || bin="$(dirname "$(catkin_find ncs_compensation controller_node | head -1)")"
plant_bin="$(dirname "$(catkin_find ncs_plant plant_node | head -1)")"
scenario="$pkg/config/paper_scenario.yaml"
# Its own master port, so a master of the user (or another test) is left alone.
export ROS_MASTER_URI=http://localhost:11421
rosmaster --core -p 11421 > "$work/master.log" 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done

# expect_refusal NODE_PATH PATTERN...: the node exits 3 and its stderr matches every pattern.
expect_refusal() {
  local exe="$1"; shift
  local err rc=0
  err="$(timeout 30 "$exe" 2>&1 >/dev/null)" || rc=$?
  [ "$rc" -eq 3 ] || { echo "exit code $rc, expected 3; stderr: $err"; return 1; }
  local p; for p in "$@"; do
    echo "$err" | grep -qE -- "$p" || { echo "message lacks /$p/: $err"; return 1; }
  done
}
# node_case CASE KEY VALUE PATTERN...: /scenario from the paper's file, KEY set to VALUE, then
# every node must refuse it.
nodes=("$plant_bin/plant_node" "$bin/controller_node" "$bin/actuator_node" "$bin/delay_proxy_node" "$bin/run_logger_node")
node_case() {
  local name="$1" key="$2" value="$3"; shift 3
  local exe
  for exe in "${nodes[@]}"; do
    rosparam delete /scenario >/dev/null 2>&1
    rosparam load "$scenario" /scenario
    rosparam set "/scenario/$key" -- "$value"
    rosparam set /run_logger/output_dir "$work/out"
    check "$(basename "$exe")_refuses_$name" expect_refusal "$exe" "$@"
  done
}
node_case dimension_mismatch plant/B "[[0.0013], [0.05], [1.0]]" "plant/B|B" "rows|dimension|must"
node_case non_stochastic delay/transition_matrix "[[0.4, 0.7, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]" "transition_matrix" "0\.4|1\.1" "sum"
node_case period_not_positive sampling_period_s "0.0" "sampling_period_s" "0" "> 0|positive"
node_case m_negative controller/m "-1" "controller.*m" "-1" ">= 0|>= 1|non-negative"
node_case horizon_below_m controller/horizon "1" "horizon" "1" "m|>="
node_case nan_gain controller/K "[[10.3, .nan]]" "K" "nan" "finite"
rosparam delete /scenario >/dev/null 2>&1; rosparam load "$scenario" /scenario

# Node-private parameters, each with its own rule.
private_case() {  # name, exe, param, value, patterns...
  local name="$1" exe="$2" param="$3" value="$4"; shift 4
  rosparam set "$param" -- "$value"
  check "$(basename "$exe")_refuses_$name" expect_refusal "$exe" "$@"
  rosparam delete "$param" >/dev/null 2>&1
}
private_case start_delay_negative "$plant_bin/plant_node" /plant/start_delay_s "-1.0" "start_delay_s" "-1" ">= 0"
private_case connection_timeout_zero "$plant_bin/plant_node" /plant/connection_timeout_s "0.0" "connection_timeout_s" "> 0"
private_case mode_unknown "$bin/actuator_node" /actuator/mode "bogus" "mode" "bogus" "compensated"
private_case silence_below_one "$bin/actuator_node" /actuator/plant_silence_periods "0.5" "plant_silence_periods" "0.5" ">= 1"
rosparam set /run_logger/output_dir "$work/out"
private_case timeout_negative "$bin/run_logger_node" /run_logger/timeout_s "-2.0" "timeout_s" "-2" ">= 0"

# The tools, given the same classes of bad scenario files.
make_bad() {  # name, sed expression
  sed "$2" "$scenario" > "$work/$1.yaml"
}
make_bad non_stochastic 's/\[0.4, 0.6, 0.0\]/[0.4, 0.7, 0.0]/'
make_bad horizon_below_m 's/horizon: 3/horizon: 1/'
make_bad period_not_positive 's/^sampling_period_s: 0.5/sampling_period_s: -0.5/'
make_bad nan_gain 's/K: \[\[10.3, 3.38\]\]/K: [[10.3, .nan]]/'
make_bad m_negative 's/^  m: 3/  m: -1/'
make_bad dimension_mismatch 's/B: \[\[0.0013\], \[0.05\]\]/B: [[0.0013], [0.05], [1.0]]/'
tool_refuses() {  # exe, args...; exit 3 and the file named in the message
  local err rc=0
  err="$(timeout 60 "$@" 2>&1 >/dev/null)" || rc=$?
  [ "$rc" -eq 3 ] || { echo "exit code $rc, expected 3; stderr: $err"; return 1; }
  echo "$err" | grep -q "\.yaml" || { echo "message does not name the file: $err"; return 1; }
}
for bad in non_stochastic horizon_below_m period_not_positive nan_gain m_negative dimension_mismatch; do
  cmp -s "$scenario" "$work/$bad.yaml" && { check "sed_changed_$bad" false; continue; }
  check "simulate_scenario_refuses_$bad" tool_refuses "$bin/simulate_scenario" --scenario "$work/$bad.yaml" --out "$work/sim_$bad"
  check "check_stability_refuses_$bad" tool_refuses "$bin/check_stability" --scenario "$work/$bad.yaml"
  check "replay_check_refuses_$bad" tool_refuses "$bin/replay_check" --scenario "$work/$bad.yaml" --results "$work"
done

# Sim time: /use_sim_time with no /clock yet -> the plant waits and publishes nothing.
sim_time_waits() {
  rosparam set /use_sim_time true
  rosparam set /plant/expected_subscribers 0
  "$plant_bin/plant_node" __name:=plant > "$work/sim_plant.log" 2>&1 &
  local pid=$!
  local got rc=0
  got="$(timeout 4 rostopic echo -n 1 /measurement 2>&1)" || rc=$?
  local alive=0; kill -0 $pid 2>/dev/null && alive=1
  kill -INT $pid 2>/dev/null; wait $pid 2>/dev/null
  rosparam set /use_sim_time false; rosparam delete /plant/expected_subscribers
  [ "$alive" -eq 1 ] || { echo "plant exited: $(tail -3 "$work/sim_plant.log")"; return 1; }
  [ "$rc" -ne 0 ] && ! echo "$got" | grep -q "sequence" || { echo "published without /clock: $got"; return 1; }
}
check plant_waits_for_clock_under_sim_time sim_time_waits

write_junit "$xml" param_refusal
