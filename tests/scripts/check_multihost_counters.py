#!/usr/bin/env python3
"""Loss accounting of the two-host DDS run (test_multihost_dds.sh).

Per stream and hop: sent = delivered + dropped by reason + lost in transit, from the senders' and
receivers' counters (plant host: the run logger's counters.csv; controller host: the last
~counters of each node in the bag) and the proxies' ground truth (~events in the bag). Injected:
Cyclone's XmitLossiness on the plant host's transmissions (the plant -> proxy_measurement hop) and
Bernoulli loss at proxy_control; every other hop must lose nothing. Exit 0 when every check holds,
1 otherwise, printing each figure and check.
"""
import argparse
import csv
import math
import sys

import rosbag


def binomial_ok(k, n, p, sigmas=5.0):
    mean, sd = n * p, math.sqrt(n * p * (1 - p))
    return abs(k - mean) <= sigmas * sd, mean, sd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--plant", required=True, help="plant host results, variant directory")
    ap.add_argument("--bag", required=True, help="controller host bag")
    ap.add_argument("--variant", default="compensated")
    ap.add_argument("--xmit-loss", type=float, required=True, help="XmitLossiness of the plant host, fraction")
    ap.add_argument("--proxy-loss", type=float, required=True, help="Bernoulli loss of proxy_control")
    a = ap.parse_args()

    counters = {}
    with open(a.plant + "/counters.csv") as f:
        for row in csv.DictReader(f):
            counters.setdefault(row["node"], {})[row["name"]] = int(row["value"])
    events = {"proxy_measurement": [], "proxy_control": []}
    ns = "/" + a.variant + "/"
    with rosbag.Bag(a.bag) as bag:
        for topic, msg, _ in bag.read_messages():
            for node in ("controller", "proxy_measurement", "proxy_control"):
                if topic == ns + node + "/counters":
                    counters[node] = dict(zip(msg.names, msg.values))  # the last one wins
            for proxy in events:
                if topic == ns + proxy + "/events":
                    events[proxy].append(msg)
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text)
        if not ok:
            failures.append(text)

    for node in ("plant", "actuator", "controller", "proxy_measurement", "proxy_control"):
        check(node in counters, "counters of %s found" % node)
    if failures:
        return 1
    pl, act, ctl = counters["plant"], counters["actuator"], counters["controller"]
    pm, pc = counters["proxy_measurement"], counters["proxy_control"]

    # Measurement stream, hop 1 (plant host -> controller host, XmitLossiness).
    sent = pl["samples"]
    seqs = sorted({e.sequence for e in events["proxy_measurement"]})
    lost_transit = sent - pm["arrived"]
    missing = sent - len([s for s in seqs if s < sent])
    print("measurement: plant sent %d, proxy_measurement arrived %d, lost in transit %d" % (sent, pm["arrived"], lost_transit))
    check(lost_transit == missing, "lost in transit (%d) = sequences absent from the proxy's ground truth (%d)" % (lost_transit, missing))
    ok, mean, sd = binomial_ok(lost_transit, sent, a.xmit_loss)
    check(lost_transit > 0 and ok, "XmitLossiness %.3f: %d lost of %d (expected %.1f +- 5 x %.1f)" % (a.xmit_loss, lost_transit, sent, mean, sd))
    # The proxy: every arrival released or dropped by a counted reason, nothing left in flight.
    for name, c, ev in (("proxy_measurement", pm, events["proxy_measurement"]), ("proxy_control", pc, events["proxy_control"])):
        dropped = c["lost_bernoulli"] + c["lost_burst"] + c["lost_trace"] + c["lost_trace_end"] + c["rejected"]
        check(c["in_flight"] == 0, "%s: nothing in flight at the end (%d)" % (name, c["in_flight"]))
        check(c["arrived"] + c["duplicated"] == c["released"] + dropped,
              "%s: arrived %d + duplicated %d = released %d + dropped %d" % (name, c["arrived"], c["duplicated"], c["released"], dropped))
        for decision in ("lost_bernoulli", "lost_burst", "rejected"):
            n = sum(1 for e in ev if e.decision == decision)
            check(n == c[decision], "%s: %s events %d = counter %d" % (name, decision, n, c[decision]))
    # Hop 2 (controller host, local DDS): proxy_measurement -> controller.
    received = sum(v for k, v in ctl.items() if k.startswith("measurement_"))
    check(received == pm["released"], "controller received %d = proxy_measurement released %d (local hop: no loss)" % (received, pm["released"]))
    # Control stream: controller -> proxy_control (local), proxy_control -> actuator (controller host -> plant host).
    check(pc["arrived"] == ctl["packets_published"],
          "proxy_control arrived %d = controller published %d (local hop: no loss)" % (pc["arrived"], ctl["packets_published"]))
    ok, mean, sd = binomial_ok(pc["lost_bernoulli"], pc["arrived"], a.proxy_loss)
    check(pc["lost_bernoulli"] > 0 and ok, "proxy Bernoulli %.3f: %d lost of %d (expected %.1f +- 5 x %.1f)" % (a.proxy_loss, pc["lost_bernoulli"], pc["arrived"], mean, sd))
    act_received = act["accepted"] + sum(v for k, v in act.items() if k.startswith("dropped_"))
    check(act_received == pc["released"],
          "actuator received %d (accepted %d + dropped by reason) = proxy_control released %d (no XmitLossiness there)" % (act_received, act["accepted"], pc["released"]))
    for node in ("plant", "controller", "proxy_measurement", "proxy_control"):
        check(counters[node].get("dds_write_failures", 0) == 0, "%s: no failed DDS writes" % node)
    print("DDS SAMPLE_LOST reported: " + ", ".join("%s %d" % (n, counters[n].get("dds_samples_lost", 0))
                                                  for n in ("actuator", "controller", "proxy_measurement", "proxy_control")))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
