#!/usr/bin/python3
"""ncs_watch: a live view of the loops without rviz (docs/reports.md).

One compact line per loop, refreshed REFRESH times a second, from the topics of a run (live or
`rosbag play`). A loop is a namespace: the paper's delay_free, uncompensated, compensated and
consistent (the default), or any other (`--loops lab/robot1,loop_0`). Per loop:
/<loop>/plant/measurement (k, y = C x, deadline misses), /<loop>/actuator/applied (age, held) and
/<loop>/*/counters (drops: the sum of every counter named dropped_* or lost_*), and, when a delay
monitor runs (docs/monitor.md), /<loop>/delay_monitor/estimate: the change test (ok / CHANGED
with its p-value), the advised horizon H* and the live mean-square margin. On a terminal the lines are redrawn in place; otherwise
(a pipe, a log) each refresh is printed as plain lines. Ends on Ctrl-C, or after --count refreshes.
"""
import argparse
import re
import sys
import threading

import rospy
import yaml
from ncs_compensation.msg import AppliedControl, Counters, DelayChainEstimate, Measurement

PAPER_LOOPS = ["delay_free", "uncompensated", "compensated", "consistent"]
COUNTER_NODES = ["plant", "sensor", "controller", "actuator", "proxy_measurement", "proxy_control"]
# A relative ROS graph name: segments of a letter then letters, digits or underscores.
LOOP_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$")


class VariantView:
    def __init__(self, name):
        self.name = name
        self.k = None
        self.y = None
        self.deadline_misses = 0
        self.age = None
        self.held = 0
        self.drops = {}  # node -> sum of its dropped_*/lost_* counters
        self.messages = 0
        self.monitor = None  # the last DelayChainEstimate, when a delay monitor runs

    def line(self):
        if self.messages == 0:
            return f"{self.name:<14} waiting for /{self.name}/plant/measurement"
        y = " ".join(f"{v:+.4f}" for v in self.y) if self.y is not None else "?"
        age = "-" if self.age is None else str(self.age)
        return (f"{self.name:<14} k={self.k:<5} y={y:<9} age={age:<3} held={self.held:<4} "
                f"drops={sum(self.drops.values()):<4} deadline_misses={self.deadline_misses}"
                + self.monitor_text())

    def monitor_text(self):
        m = self.monitor
        if m is None:
            return ""
        test = ("filling" if not m.tested else
                f"{'CHANGED' if m.alarm else 'ok'} p={m.p_value:.2g}")
        margin = f"{m.ms_margin:+.3f}" if m.stability_known else "?"
        advised = str(m.advised_horizon) if m.advised_horizon >= 0 else ">10"
        return f" chain={test} H*={advised} ms_margin={margin}"


def output_matrix():
    """C from the scenario on the parameter server (loaded at /scenario by the launch files)."""
    try:
        plant = rospy.get_param("/scenario/plant")
        return plant["C"]
    except (KeyError, rospy.ROSException):
        return None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--loops", default=",".join(PAPER_LOOPS),
                   help="comma-separated loop namespaces (default: the paper's four loops)")
    p.add_argument("--refresh", type=float, default=4.0, help="refreshes per second (default 4)")
    p.add_argument("--count", type=int, default=0, help="stop after this many refreshes (0: until Ctrl-C)")
    p.add_argument("--plain", action="store_true", help="plain lines even on a terminal")
    p.add_argument("--scenario", help="scenario YAML for C (default: the /scenario parameter)")
    a = p.parse_args(rospy.myargv()[1:])
    variants = [v.strip("/") for v in a.loops.split(",") if v]
    bad = [v for v in variants if not LOOP_NAME.match(v)]
    if bad or not variants:
        sys.exit(f"ncs_watch: --loops: {(bad or [a.loops])[0]!r} is not a loop namespace "
                 "(segments of a letter then letters, digits or _, joined by /)")
    if not a.refresh > 0:
        sys.exit(f"ncs_watch: --refresh: {a.refresh} must be > 0")
    rospy.init_node("ncs_watch", anonymous=True, disable_signals=False)
    C = None
    if a.scenario:
        with open(a.scenario) as f:
            C = yaml.safe_load(f)["plant"]["C"]
    else:
        C = output_matrix()
    lock = threading.Lock()
    views = {v: VariantView(v) for v in variants}

    def on_measurement(msg, view):
        with lock:
            view.messages += 1
            view.k = msg.k
            view.deadline_misses = msg.deadline_misses
            if C is not None:
                view.y = [sum(c * x for c, x in zip(row, msg.x)) for row in C]

    def on_applied(msg, view):
        with lock:
            view.age = msg.age
            view.held += 1 if msg.held else 0

    def on_estimate(msg, view):
        with lock:
            view.monitor = msg

    def on_counters(msg, args):
        view, node = args
        with lock:
            view.drops[node] = sum(val for name, val in zip(msg.names, msg.values)
                                   if name.startswith("dropped_") or name.startswith("lost_"))

    subs = []
    for v, view in views.items():
        subs.append(rospy.Subscriber(f"/{v}/plant/measurement", Measurement, on_measurement, view, queue_size=100))
        subs.append(rospy.Subscriber(f"/{v}/actuator/applied", AppliedControl, on_applied, view, queue_size=100))
        subs.append(rospy.Subscriber(f"/{v}/delay_monitor/estimate", DelayChainEstimate, on_estimate, view,
                                     queue_size=2))
        for node in COUNTER_NODES:
            subs.append(rospy.Subscriber(f"/{v}/{node}/counters", Counters, on_counters, (view, node),
                                         queue_size=10))
    tty = sys.stdout.isatty() and not a.plain
    rate = rospy.Rate(a.refresh)
    refreshes = 0
    while not rospy.is_shutdown():
        with lock:
            lines = [views[v].line() for v in variants]
        if tty:
            if refreshes:
                sys.stdout.write(f"\x1b[{len(lines)}F")
            sys.stdout.write("".join(f"\x1b[2K{line}\n" for line in lines))
        else:
            sys.stdout.write("\n".join(lines) + "\n")
        sys.stdout.flush()
        refreshes += 1
        if a.count and refreshes >= a.count:
            break
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
    return 0


if __name__ == "__main__":
    sys.exit(main())
