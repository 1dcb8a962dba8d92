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
# Its own master on a free port, so a master of the user (or another run of this test) is left
# alone.
port="$(free_port)"
export ROS_MASTER_URI=http://localhost:$port
rosmaster --core -p "$port" > "$work/master.log" 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done

# expect_refusal MESSAGE COMMAND...: the command exits 3 and its stderr contains MESSAGE, the
# exact text naming the parameter, the value and the rule (a fixed string, not a pattern).
expect_refusal() {
  local message="$1"; shift
  local err rc=0
  err="$(timeout 60 "$@" 2>&1 >/dev/null)" || rc=$?
  [ "$rc" -eq 3 ] || { echo "exit code $rc, expected 3; stderr: $err"; return 1; }
  echo "$err" | grep -qF -- "$message" || { echo "message lacks '$message': $err"; return 1; }
}
# node_case CASE KEY VALUE MESSAGE: /scenario from the paper's file, KEY set to VALUE, then every
# node must refuse it with "invalid configuration: param /scenario: MESSAGE".
nodes=("$plant_bin/plant_node" "$bin/controller_node" "$bin/actuator_node" "$bin/delay_proxy_node" "$bin/run_logger_node")
node_case() {
  local name="$1" key="$2" value="$3" message="$4"
  local exe
  for exe in "${nodes[@]}"; do
    rosparam delete /scenario >/dev/null 2>&1
    rosparam load "$scenario" /scenario
    rosparam set "/scenario/$key" -- "$value"
    rosparam set /run_logger/output_dir "$work/out"
    check "$(basename "$exe")_refuses_$name" expect_refusal \
      "invalid configuration: param /scenario: $message" "$exe"
  done
}
node_case dimension_mismatch plant/B "[[0.0013], [0.05], [1.0]]" \
  "plant.B: value 3x1 is invalid: must be 2x1 (rows = rows of A)"
node_case non_stochastic delay/transition_matrix "[[0.4, 0.7, 0.0], [0.2, 0.3, 0.5], [0.2, 0.3, 0.5]]" \
  "delay.transition_matrix[0]: value [0.4, 0.7, 0] is invalid: row sums to 1.1; each row must sum to 1"
node_case period_not_positive sampling_period_s "0.0" \
  "sampling_period_s: value 0.000000 is invalid: must be > 0 (seconds)"
node_case m_negative controller/m "-1" "controller.m: value -1 is invalid: must be >= 0"
node_case horizon_below_m controller/horizon "1" \
  "controller.horizon: value 1 is invalid: must be >= m = 3 (the packet must cover every normal age)"
node_case nan_gain controller/K "[[10.3, .nan]]" "controller.K[0][1]: value 'nan' is invalid: must be finite"
node_case fallback_gain_size controller/fallback_K "[[10.3]]" \
  "controller.fallback_K: value 1x1 is invalid: must be 1x2 (inputs x states), like controller.K: it acts on the same state"
node_case operating_point_size operating_point/x "[0.5, 0.0, 1.0]" \
  "operating_point.x: value 3 entries is invalid: must have one entry per measured state of the plant (2)"
rosparam delete /scenario >/dev/null 2>&1; rosparam load "$scenario" /scenario

# Node-private parameters, each with its own rule.
private_case() {  # name, exe, param, value, message after "param <node ns>: "
  local name="$1" exe="$2" param="$3" value="$4" message="$5"
  rosparam set "$param" -- "$value"
  check "$(basename "$exe")_refuses_$name" expect_refusal \
    "invalid configuration: param ${param%/*}: $message" "$exe"
  rosparam delete "$param" >/dev/null 2>&1
}
private_case start_delay_negative "$plant_bin/plant_node" /plant/start_delay_s "-1.0" \
  "start_delay_s: value -1.000000 is invalid: must be >= 0 s"
private_case connection_timeout_zero "$plant_bin/plant_node" /plant/connection_timeout_s "0.0" \
  "connection_timeout_s: value 0.000000 is invalid: must be > 0 s"
private_case mode_unknown "$bin/actuator_node" /actuator/mode "bogus" \
  "mode: value 'bogus' is invalid: must be compensated, uncompensated or consistent"
private_case silence_below_one "$bin/actuator_node" /actuator/plant_silence_periods "0.5" \
  "plant_silence_periods: value 0.500000 is invalid: must be >= 1"
private_case fallback_unknown "$bin/actuator_node" /actuator/fallback "pray" \
  "fallback: value 'pray' is invalid: must be safe_command, hold_last or local_feedback"
private_case fallback_without_hold_timeout "$bin/actuator_node" /actuator/fallback "local_feedback" \
  "fallback: value local_feedback with hold_timeout_s 0 is invalid: the fallback is entered after hold_timeout_s without a fresh packet; with 0 (hold without limit) it could never engage: set hold_timeout_s > 0"
private_case command_on_shutdown_unknown "$bin/actuator_node" /actuator/command_on_shutdown "zeros" \
  "command_on_shutdown: value 'zeros' is invalid: must be safe_command or none"
private_case command_watch_zero "$bin/actuator_node" /actuator/command_subscriber_timeout_s "0.0" \
  "command_subscriber_timeout_s: value 0.000000 is invalid: must be in (0, 3600) s"
rosparam set /run_logger/output_dir "$work/out"
private_case timeout_negative "$bin/run_logger_node" /run_logger/timeout_s "-2.0" \
  "timeout_s: value -2.000000 is invalid: must be >= 0 s (0: no timeout)"
# The sensor's estimator (issue 26): ~nis_window without the scenario's estimator block, and an
# estimator block whose C misses the paper plant's unstable mode.
rosparam set /sensor/state "[a/position, b/position]"
private_case nis_window_without_estimator "$bin/sensor_node" /sensor/nis_window "100" \
  "nis_window: value (set) is invalid: only with the scenario's estimator block (there is no filter to test)"
rosparam set /scenario/estimator "{C: [[1.0, -1.0]], measurement_std: [0.1], process_std: [0.01, 0.01]}"
check sensor_node_refuses_undetectable_estimator expect_refusal \
  "estimator: value C = [[1, -1]] is invalid: (A, C) must be detectable: rank [lambda I - A; C] = 1 < n = 2" \
  "$bin/sensor_node"
rosparam delete /scenario/estimator >/dev/null 2>&1; rosparam delete /sensor >/dev/null 2>&1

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
# The tools name the file, then key, value and rule as the nodes do (the value as written there).
declare -A tool_message=(
  [non_stochastic]="delay.transition_matrix[0]: value [0.4, 0.7, 0] is invalid: row sums to 1.1; each row must sum to 1"
  [horizon_below_m]="controller.horizon: value 1 is invalid: must be >= m = 3 (the packet must cover every normal age)"
  [period_not_positive]="sampling_period_s: value -0.500000 is invalid: must be > 0 (seconds)"
  [nan_gain]="controller.K[0][1]: value '.nan' is invalid: must be finite"
  [m_negative]="controller.m: value -1 is invalid: must be >= 0"
  [dimension_mismatch]="plant.B: value 3x1 is invalid: must be 2x1 (rows = rows of A)"
)
for bad in non_stochastic horizon_below_m period_not_positive nan_gain m_negative dimension_mismatch; do
  cmp -s "$scenario" "$work/$bad.yaml" && { check "sed_changed_$bad" false; continue; }
  file="$work/$bad.yaml" message="${tool_message[$bad]}"
  check "simulate_scenario_refuses_$bad" expect_refusal "simulate_scenario: $file: $message" \
    "$bin/simulate_scenario" --scenario "$file" --out "$work/sim_$bad"
  check "check_stability_refuses_$bad" expect_refusal "check_stability: $file: $message" \
    "$bin/check_stability" --scenario "$file"
  check "design_gain_refuses_$bad" expect_refusal "design_gain: $file: $message" \
    "$bin/design_gain" --scenario "$file" --output "$work/gain_$bad.yaml"
  check "replay_check_refuses_$bad" expect_refusal "replay_check: $file: $message" \
    "$bin/replay_check" --scenario "$file" --results "$work"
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
