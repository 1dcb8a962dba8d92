#!/usr/bin/env python3
"""One-way latency of the loop's measurement channel, from a run's bag (docs/multihost_dds.md
): for every measurement of a variant, the time from the sensor's send_stamp (and
from the sample stamp t_k) to its arrival at proxy_measurement (the ProxyEvent's t_in, taken on
receipt, before any emulated delay). Prints count, mean, median, p99 and max in microseconds.
Usage: channel_latency.py BAG [--variant compensated]
"""
import argparse
import statistics
import sys

import rosbag


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bag")
    ap.add_argument("--variant", default="compensated")
    a = ap.parse_args()
    ns = "/" + a.variant + "/"
    sent, arrived = {}, {}
    with rosbag.Bag(a.bag) as bag:
        for topic, msg, _ in bag.read_messages(topics=[ns + "plant/measurement", ns + "proxy_measurement/events"]):
            if topic.endswith("plant/measurement"):
                sent[(msg.plant_session, msg.sequence)] = (msg.send_stamp.to_sec(), msg.sample_stamp.to_sec())
            else:
                arrived[(msg.session, msg.sequence)] = msg.t_in.to_sec()
    keys = sorted(set(sent) & set(arrived))
    if not keys:
        print("no measurement both sent and arrived in %s (variant %s)" % (a.bag, a.variant))
        return 1
    for name, idx in (("send_stamp -> proxy receipt", 0), ("sample_stamp -> proxy receipt", 1)):
        us = sorted((arrived[k] - sent[k][idx]) * 1e6 for k in keys)
        print("%-30s n=%d mean=%.0f median=%.0f p99=%.0f max=%.0f us" % (
            name, len(us), statistics.mean(us), statistics.median(us), us[int(0.99 * (len(us) - 1))], us[-1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
