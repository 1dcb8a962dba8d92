#!/usr/bin/env bash
# Two hosts over Cyclone DDS: network namespaces ncs_plant_host (10.213.0.1) and ncs_ctrl_host
# (10.213.0.2), created here and joined by a veth pair, a roscore in each, the compensated loop
# over DDS with both delay proxies on the controller host. Checks that the logged trajectory
# replays exactly (replay_check) and that the injected losses, Bernoulli loss at proxy_control
# and Cyclone's XmitLossiness on the plant host's transmissions, are all accounted for
# (check_multihost_counters.py). Removes the namespaces on every exit path. Not root: says so and
# writes a JUnit <skipped/> case (counted as skipped, not passed).
# Usage: test_multihost_dds.sh JUNIT_XML   (registered with catkin_run_tests_target)
set -u
xml="$1"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
JUNIT_SUITE=multihost_dds
# shellcheck source=junit_checks.sh
source "$here/junit_checks.sh"
if [ "$(id -u)" -ne 0 ]; then
  skip two_namespaces_over_dds "not root: network namespaces need root (ip netns); not run"
  write_junit "$xml" multihost_dds
  exit 0
fi
P=ncs_plant_host C=ncs_ctrl_host
PA=10.213.0.1 CA=10.213.0.2
work="$(mktemp -d /tmp/ncs_multihost.XXXXXX)"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null; done
  sleep 2
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  ip netns pids "$P" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
  ip netns pids "$C" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
  ip netns del "$P" 2>/dev/null
  ip netns del "$C" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

finish() { write_junit "$xml" multihost_dds; exit; }

setup_hosts() {
  ip netns del "$P" 2>/dev/null; ip netns del "$C" 2>/dev/null  # left over from a killed run
  ip netns add "$P" && ip netns add "$C" &&
    ip link add ncs_veth_p netns "$P" type veth peer name ncs_veth_c netns "$C" &&
    ip -n "$P" addr add "$PA/30" dev ncs_veth_p && ip -n "$C" addr add "$CA/30" dev ncs_veth_c &&
    ip -n "$P" link set lo up && ip -n "$C" link set lo up &&
    ip -n "$P" link set ncs_veth_p up && ip -n "$C" link set ncs_veth_c up &&
    ip -n "$P" -o addr show ncs_veth_p | grep -q "$PA/30" && ip -n "$C" -o addr show ncs_veth_c | grep -q "$CA/30"
}
check namespaces_joined_by_veth setup_hosts
last_failed && finish

# Cyclone: the shipped unicast config; the plant host's copy also drops 5 % of its transmissions.
cfg="$(rospack find ncs_launch)/cyclonedds/unicast.xml"
sed 's|</Discovery>|</Discovery>\n    <Internal><Test><XmitLossiness>50</XmitLossiness></Test></Internal>|' "$cfg" >"$work/plant_lossy.xml"
proxy_cfg="$work/proxy_control_lossy.yaml"
# (the age model refuses loss: it fixes every release instant) a constant 5 ms and 5 % Bernoulli loss
printf 'seed: 7\ndelay: {model: constant, delay_s: 0.005}\nloss: {model: bernoulli, probability: 0.05}\n' >"$proxy_cfg"
host_env() {  # netns, own address, peer address, cyclone config, master port
  echo "ROS_MASTER_URI=http://$2:$5 ROS_IP=$2 ROS_HOME=$work/ros_home_$1 CYCLONEDDS_URI=file://$4 NCS_DDS_SELF=$2 NCS_DDS_PEER=$3"
}
penv="$(host_env "$P" "$PA" "$CA" "$work/plant_lossy.xml" 11511) NCS_DDS_INTERFACE=ncs_veth_p"
cenv="$(host_env "$C" "$CA" "$PA" "$cfg" 11512) NCS_DDS_INTERFACE=ncs_veth_c"
# shellcheck disable=SC2086
ip netns exec "$P" env $penv timeout 200 roscore -p 11511 >"$work/roscore_p.log" 2>&1 & pids+=($!)
# shellcheck disable=SC2086
ip netns exec "$C" env $cenv timeout 200 roscore -p 11512 >"$work/roscore_c.log" 2>&1 & pids+=($!)
wait_master() {  # netns, env
  local i
  for i in $(seq 1 60); do
    # shellcheck disable=SC2086
    ip netns exec "$1" env $2 timeout 5 rosparam list >/dev/null 2>&1 && return 0
    sleep 0.5
  done
  return 1
}
wait_masters() { wait_master "$P" "$penv" || { echo "no roscore in $P"; return 1; }; wait_master "$C" "$cenv" || { echo "no roscore in $C"; return 1; }; }
check roscore_on_each_host wait_masters
last_failed && finish

mkdir -p "$work/plant"
# shellcheck disable=SC2086
ip netns exec "$C" env $cenv timeout 150 roslaunch -p 11512 ncs_launch dds_controller_host.launch \
  proxy_control_config:="$proxy_cfg" bag:="$work/ctrl.bag" output:=log >"$work/ctrl.log" 2>&1 & ctrl_pid=$!
pids+=($ctrl_pid)
# shellcheck disable=SC2086
check plant_host_run_writes_results bash -c "ip netns exec $P env $penv timeout 120 roslaunch -p 11511 ncs_launch \
  dds_plant_host.launch output_dir:='$work/plant' output:=log > '$work/plant.log' 2>&1; test -f '$work/plant/summary.csv'"
sleep 3  # two more 1 Hz counters on the controller host, after the last packet
kill -INT "$ctrl_pid" 2>/dev/null
for _ in $(seq 1 30); do kill -0 "$ctrl_pid" 2>/dev/null || break; sleep 0.5; done
check controller_host_bag_recorded test -f "$work/ctrl.bag"
scenario="$(rospack find ncs_compensation)/config/paper_scenario.yaml"
check replay_equals_core_simulator "$(catkin_find --first-only ncs_compensation replay_check 2>/dev/null || echo replay_check)" \
  --scenario "$scenario" --results "$work/plant" --variants compensated
check losses_accounted /usr/bin/python3 "$here/check_multihost_counters.py" --plant "$work/plant/compensated" \
  --bag "$work/ctrl.bag" --xmit-loss 0.05 --proxy-loss 0.05
if [[ "$*" == *--keep* ]] || [ -n "${NCS_KEEP:-}" ]; then cp -r "$work" "/tmp/ncs_multihost_kept"; fi
finish
