#!/usr/bin/python3
"""replay_controller: a recorded run's measurements played into a fresh controller, and the check
that it sent the recorded control packets again (docs/loops_and_replay.md).

  replay_controller.py            node mode (replay_controller.launch): private parameters
                                  ~bag, ~ns, ~measurement_topic, ~output, ~rate, ~timeout_s
  replay_controller.py check --recorded BAG --replayed BAG --ns NS
                                  exit 0 when the replayed control packets equal the recorded
                                  ones bit for bit, 1 otherwise (first difference printed)

Node mode, under /use_sim_time: publishes /clock at the first measurement's bag time, waits until
the controller's subscription to NS/<measurement_topic> and this node's subscription to
NS/controller/control are connected (so no packet is lost at the start, unlike a bare `rosbag
play`), then plays each recorded measurement at its bag time (/clock advanced to it first) at
~rate times the recorded pace, collects the controller's packets until as many as the bag recorded
have arrived (or ~timeout_s wall seconds after the last measurement) and writes them to ~output.
Exit codes: 0 done, 1 check failed, 2 usage, 3 bad input, 4 I/O.
"""
import argparse
import struct
import sys
import threading
import time

import rosbag
import rospy
from rosgraph_msgs.msg import Clock
from ncs_compensation.msg import ControlPacket

# What a packet must reproduce; send_stamp, controller_session and sequence belong to the process
# and the moment, and header.seq is roscpp's.
COMPARED = ["plant_session", "source_k", "sample_stamp", "inputs", "horizon", "u"]


class InputError(Exception):
    pass


def topic_of(ns, name):
    return "/" + ns.strip("/") + "/" + name.strip("/")


def read_topic(path, topic):
    """[(bag time, message)] of @p topic, in bag order."""
    try:
        with rosbag.Bag(path) as bag:
            return [(t, m) for _, m, t in bag.read_messages(topics=[topic])]
    except (OSError, rosbag.ROSBagException) as e:
        raise InputError(f"{path}: cannot read the bag ({e})")


def bits(values):
    """The doubles' IEEE bit patterns: equal only if every value is bit for bit the same."""
    return struct.pack(f"<{len(values)}d", *values)


def difference(a, b):
    """None if packets @p a and @p b agree on COMPARED (u bit for bit), else what differs."""
    for field in COMPARED:
        x, y = getattr(a, field), getattr(b, field)
        if field == "u":
            if len(x) != len(y) or bits(x) != bits(y):
                return f"u {list(x)} != {list(y)}"
        elif x != y:
            return f"{field} {x} != {y}"
    return None


def check(recorded_bag, replayed_bag, ns):
    topic = topic_of(ns, "controller/control")
    recorded = [m for _, m in read_topic(recorded_bag, topic)]
    replayed = [m for _, m in read_topic(replayed_bag, topic)]
    print(f"replay_controller check: {topic}: {len(recorded)} recorded packets, {len(replayed)} replayed")
    if not recorded:
        raise InputError(f"{recorded_bag}: no messages on {topic}")
    failed = len(recorded) != len(replayed)
    if failed:
        print(f"replay_controller check: FAIL: {len(recorded)} recorded, {len(replayed)} replayed")
    for i, (a, b) in enumerate(zip(recorded, replayed)):
        d = difference(a, b)
        if d:
            print(f"replay_controller check: FAIL: packet {i} (source_k {a.source_k}): {d}")
            return 1
    if failed:
        return 1
    print(f"replay_controller check: OK: all {len(recorded)} packets equal bit for bit")
    return 0


def wait_wall(condition, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    while not condition():
        if rospy.is_shutdown():
            raise InputError(f"stopped while waiting for {what}")
        if time.monotonic() > deadline:
            raise InputError(f"{what}: not within {timeout_s} s")
        time.sleep(0.01)


def play():
    rospy.init_node("replay_controller")
    bag_path = rospy.get_param("~bag")
    ns = rospy.get_param("~ns")
    measurement_topic = topic_of(ns, rospy.get_param("~measurement_topic", "controller/measurement"))
    control_topic = topic_of(ns, "controller/control")
    output = rospy.get_param("~output")
    rate = float(rospy.get_param("~rate", 1.0))
    timeout_s = float(rospy.get_param("~timeout_s", 10.0))
    if not rate > 0:
        raise InputError(f"~rate {rate}: must be > 0")
    if not rospy.get_param("/use_sim_time", False):
        raise InputError("/use_sim_time must be true: the controller must run on the bag's clock")
    measurements = read_topic(bag_path, measurement_topic)
    expected = len(read_topic(bag_path, control_topic))
    if not measurements:
        raise InputError(f"{bag_path}: no messages on {measurement_topic}")

    received, lock = [], threading.Lock()

    def on_control(msg):
        with lock:
            received.append((rospy.Time.now(), msg))

    clock = rospy.Publisher("/clock", Clock, queue_size=10)
    pub = rospy.Publisher(measurement_topic, type(measurements[0][1]), queue_size=len(measurements))
    sub = rospy.Subscriber(control_topic, ControlPacket, on_control, queue_size=len(measurements) + 10,
                           tcp_nodelay=True)
    start = measurements[0][0] - rospy.Duration(0.001)
    # The controller waits for a valid /clock before it subscribes: give it one, keep giving it.
    def connected():
        clock.publish(Clock(clock=start))
        return pub.get_num_connections() > 0 and sub.get_num_connections() > 0
    wait_wall(connected, 30.0, f"the controller's subscription to {measurement_topic} and its {control_topic}")
    time.sleep(0.2)  # the connections are counted on our side first: let the other side settle
    rospy.loginfo(f"replay_controller: playing {len(measurements)} measurements of {measurement_topic} "
                  f"into the controller at {rate} x, expecting {expected} control packets")
    wall0 = time.monotonic()
    for t, msg in measurements:
        due = wall0 + (t - start).to_sec() / rate
        delay = due - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        clock.publish(Clock(clock=t))
        pub.publish(msg)
    last = measurements[-1][0]
    try:
        wait_wall(lambda: len(received) >= expected, timeout_s, f"{expected} control packets")
    except InputError as e:
        rospy.logerr(f"replay_controller: {e} (got {len(received)}); writing what arrived")
    clock.publish(Clock(clock=last + rospy.Duration(0.001)))
    with lock:
        packets = list(received)
    try:
        with rosbag.Bag(output, "w") as out:
            for stamp, msg in packets:
                out.write(control_topic, msg, stamp if not stamp.is_zero() else last)
    except OSError as e:
        print(f"replay_controller: cannot write {output}: {e}", file=sys.stderr)
        return 4
    rospy.loginfo(f"replay_controller: played {len(measurements)} measurements, received {len(packets)} "
                  f"control packets ({expected} recorded), wrote {output}")
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] == "check":
        p = argparse.ArgumentParser(prog="replay_controller.py check", description=__doc__,
                                    formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("--recorded", required=True, help="the run's bag (ncs.bag)")
        p.add_argument("--replayed", required=True, help="the packets replay_controller wrote")
        p.add_argument("--ns", required=True, help="the loop namespace, e.g. compensated or lab/robot1")
        a = p.parse_args(argv[2:])
        return check(a.recorded, a.replayed, a.ns)
    return play()


if __name__ == "__main__":
    try:
        sys.exit(main(rospy.myargv(sys.argv)))
    except InputError as e:
        print(f"replay_controller: error: {e}", file=sys.stderr)
        sys.exit(3)
    except KeyError as e:
        print(f"replay_controller: error: missing parameter {e}", file=sys.stderr)
        sys.exit(2)
