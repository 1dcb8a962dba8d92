#!/usr/bin/env python3
"""Tables, goals and the PNG of tests/bench/bench_scale.sh from its ROW lines (prints figures,
asserts nothing; docs/benchmarks.md). Debian python3 only (python3-matplotlib).
Usage: scale_table.py --part scale|dds --raw FILE [--png FILE] [--duration S]
"""
import argparse
import math
import os
import re
import sys
import textwrap

SUMMARY = re.compile(r"n=(\d+)(?: p50=([\d.]+) p99=([\d.]+) max=([\d.]+))?")


def parse(path):
    """label -> {"scale": {...}, "timer": {...}}; and the list of capped labels."""
    rows, capped = {}, []
    for line in open(path, encoding="utf-8"):
        f = line.split()
        if len(f) < 3 or f[0] != "ROW":
            continue
        if f[1] == "capped":
            capped.append(f[2])
            continue
        if f[1] not in ("scale", "timer", "hop"):
            continue
        d = {}
        for k, v in re.findall(r"(\w+)=([^\s{}]+)", re.sub(r"\w+\{[^}]*\}", "", line)):
            d[k] = v
        m = re.search(r"thr\{([^}]*)\}", line)
        if m and m.group(1):
            d["thr"] = [(k, float(v)) for k, v in (t.rsplit("=", 1) for t in m.group(1).split(";"))]
        for name in ("lat", "rcv"):
            m = re.search(name + r"\{([^}]*)\}", line)
            if m:
                s = SUMMARY.match(m.group(1))
                d[name] = (int(s.group(1)),) + tuple(float(x) for x in s.groups()[1:] if x)
        if f[1] == "timer":
            s = SUMMARY.search(line)
            d["n"] = int(s.group(1))
            d["p50"], d["p99"], d["max"] = (float(x) for x in s.groups()[1:])
        rows.setdefault(f[2], {})[f[1]] = d
    return rows, capped


def split_label(label):
    """process_100Hz_20 -> ("process", "100Hz", 20)."""
    mode, rate, n = label.rsplit("_", 2)
    return mode, rate, int(n)


def ms(summary, idx):
    return "%.3f" % summary[idx] if summary and len(summary) > idx else "n/a"


def bare_per1e4(t):
    return 1e4 * int(t["over_thr"]) / t["n"] if t and t.get("n") else None


def fails(s):
    return int(s["loops_ran"]) != int(s["loops"]) or float(s["per1e4"]) > 0


def hop_floor(rows):
    """The floor under a composed loop's CPU per sample, from hop_probe's 1- and 7-hop runs."""
    runs = {}
    for label, r in rows.items():
        if "hop" in r and label.startswith("hop_"):
            _, rate, hops = label.split("_")
            runs.setdefault(rate, {})[int(hops)] = float(r["hop"]["cpu_us_per_sample"])
    if not runs:
        return
    print()
    print(textwrap.fill(
        "The floor (tests/bench/hop_probe.cpp): roscpp's intra-process delivery alone, no loop "
        "code, in one process. A real-time thread wakes at absolute instants and publishes a "
        "Measurement by pointer; relays subscribed as the loop subscribes (one LoopQueueGroup) "
        "pass it on. CPU of the process per sample with 1 and 7 deliveries: one delivery = the "
        "difference / 6; the rest is the timer's and the queue thread's wake-ups and the "
        "process's own idle threads. A composed loop sample has 6 deliveries and 2 wake-ups "
        "(plant step, actuator tick: the callbacks run on them, LoopQueueGroup::InlineScope), "
        "so its floor is 6 deliveries + the rest; on top of it come the loop's own work and, "
        "here, the probe's subscriptions (2 messages a sample serialized and written to TCP by "
        "roscpp's threads: loop_manager in the table above).", 100))
    print()
    print("| rate | 1 delivery, CPU µs / sample | 7 deliveries | one delivery | the rest "
          "(2 wake-ups, idle threads) | floor of a composed loop sample: 6 deliveries + the rest |")
    print("|---|---|---|---|---|---|")
    for rate in [r for r in ("100Hz", "1kHz") if r in runs]:
        h = runs[rate]
        if 1 not in h or 7 not in h:
            continue
        one = (h[7] - h[1]) / 6.0
        rest = h[1] - one
        print("| %s | %.1f | %.1f | %.1f | %.1f | %.1f |" % (
            rate, h[1], h[7], one, rest, 6 * one + rest))


def scale(rows, capped, png, duration, max_proc):
    print(textwrap.fill(
        "Loops loop_0..loop_{N-1} of loop.launch (paper scenario, compensated actuators, "
        "passthrough proxies: zero injected delay), all on this machine; each point a window of "
        "%s s that opens when every loop has sent a sample k >= 0 (tests/bench/scale_probe.cpp). "
        "Misses: the plant's own count (no valid value for an instant: "
        "Measurement.deadline_misses) plus the actuator's late ticks "
        "(AppliedControl.deadline_miss), per 10^4 loop samples. Latency: sample to applied, "
        "AppliedControl stamp − t_s of the applied packet (θT + r_k·T + jitter). CPU: "
        "utime+stime of every process of the launch (process mode: the five nodes of each loop; "
        "composed: one loop_manager holding every loop's nodelets, loop.launch composed:=true "
        "manager:=/loop_manager start_manager:=false, and each loop's five `nodelet load` "
        "clients) over the window / loop samples. RSS: VmRSS summed "
        "over those processes. The probe subscribes to every loop's measurement and applied "
        "topics (what a rosbag of them costs the loops: in a manager the publishers serialize "
        "for it). Bare timer: a SCHED_FIFO thread at the loop threads' priority waking at 1 kHz "
        "over the same window (tests/bench/timer_probe.cpp), wake-ups later than θT per 10^4. "
        "Each mode stops after the first N that fails (a miss, or a loop that did not run); "
        "process mode is capped at %d loops (5 processes a loop). Real-time priorities as the "
        "nodes set them (SCHED_FIFO when run as root)." % (duration, max_proc), 100))
    print()
    print("| mode | rate | N | loops ran | samples | plant misses | late ticks | misses / 10^4 "
          "| latency p50 / p99 (ms) | CPU µs / loop sample | RSS MB (processes) "
          "| bare timer late > θT / 10^4 | misses / bare |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    points = {}
    for label, r in rows.items():
        if "scale" not in r:
            continue
        mode, rate, n = split_label(label)
        points.setdefault((mode, rate), []).append((n, r["scale"], r.get("timer")))
    order = [(m, r) for r in ("100Hz", "1kHz") for m in ("process", "composed")]
    for key in order:
        for n, s, t in sorted(points.get(key, []), key=lambda p: p[0]):
            if float(s["window_s"]) == 0:
                print("| %s | %s | %d | did not start: %s of %d loops sent a sample in time "
                      "| | | | | | | %s (%s) | | |" % (key[0], key[1], n, s.get("started", "?"), n,
                                                      s["rss_mb"], s["procs"]))
                continue
            b = bare_per1e4(t)
            ratio = "—"
            if b is not None:
                mis = float(s["per1e4"])
                ratio = "%.2f" % (mis / b) if b > 0 else ("0/0" if mis == 0 else "inf")
            print("| %s | %s | %d | %s | %s | %s | %s | %s | %s / %s | %s | %s (%s) | %s | %s |" % (
                key[0], key[1], n, s["loops_ran"], s["samples"], s["plant_misses"],
                s["late_ticks"], s["per1e4"], ms(s.get("lat"), 1), ms(s.get("lat"), 2),
                s["cpu_us_per_sample"], s["rss_mb"], s["procs"],
                "%.2f" % b if b is not None else "—", ratio))
    for c in capped:
        mode, rate, n = split_label(c)
        print("| %s | %s | %d | not run: process mode capped at %d loops | | | | | | | | | |"
              % (mode, rate, n, max_proc))
    print()
    print(textwrap.fill(
        "Where the CPU of a loop sample goes: the same points, CPU µs per loop sample by thread "
        "name (largest first). The loop's threads are named (plant step, actuator tick, loop "
        "queue: the callbacks of a loop's nodes in a process, proxy release); roscpp's threads "
        "(its poll thread writing to TCP subscribers, the global-queue spinner, the master "
        "connection) carry their process's name: loop_manager and nodelet (the load clients) "
        "when composed, each node's binary otherwise.", 100))
    print()
    print("| mode | rate | N | CPU µs / loop sample | by thread, µs / loop sample |")
    print("|---|---|---|---|---|")
    for key in order:
        for n, s, _ in sorted(points.get(key, []), key=lambda p: p[0]):
            if float(s["window_s"]) == 0 or "thr" not in s:
                continue
            print("| %s | %s | %d | %s | %s |" % (
                key[0], key[1], n, s["cpu_us_per_sample"],
                ", ".join("%s %.1f" % t for t in s["thr"] if t[1] >= 0.05)))
    hop_floor(rows)
    print()
    print("Largest N with 0 misses (all loops ran):")
    print()
    best = {}
    for key in order:
        ok = [n for n, s, _ in points.get(key, []) if not fails(s)]
        best[key] = max(ok) if ok else None
        print("- %s, %s: %s" % (key[0], key[1], best[key] if ok else "none"))
    print()
    print("Goals of issue 14 on this run:")
    print()
    for mode in ("process", "composed"):
        good = [(n, s) for n, s, _ in points.get((mode, "100Hz"), []) if n >= 50 and not fails(s)]
        cheap = [(n, s) for n, s in good if float(s["cpu_us_per_sample"]) <= 100.0]
        print("- 100 Hz, %s: >= 50 loops with 0 misses and <= 0.1 ms CPU per loop sample: %s" % (
            mode, "met (N = %s)" % ", ".join(str(n) for n, _ in cheap) if cheap else "not met"))
    ratios = []
    for n, s, t in sorted(points.get(("composed", "1kHz"), []), key=lambda p: p[0]):
        b = bare_per1e4(t)
        if b is None:
            continue
        mis = float(s["per1e4"])
        ratios.append((n, mis <= 1.5 * b and int(s["loops_ran"]) == int(s["loops"])))
    if ratios:
        print("- 1 kHz, composed misses <= 1.5 x the bare timer's late wake-ups: " + ", ".join(
            "N = %d %s" % (n, "met" if ok else "not met") for n, ok in ratios))
    else:
        print("- 1 kHz, composed misses <= 1.5 x the bare timer's late wake-ups: not measured")
    if png:
        plot(points, png)


def plot(points, png):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("\n(no PNG: python3-matplotlib is not installed)")
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for (mode, rate), pts in sorted(points.items()):
        # A point whose window never opened measured nothing.
        pts = sorted((p for p in pts if float(p[1]["window_s"]) > 0), key=lambda p: p[0])
        ns = [p[0] for p in pts]
        style = "-o" if mode == "composed" else "--s"
        a1.plot(ns, [float(p[1]["cpu_us_per_sample"]) for p in pts], style, label=mode + " " + rate)
        # log scale: 0 misses are drawn at 0.1 per 10^4
        a2.plot(ns, [max(float(p[1]["per1e4"]), 0.1) for p in pts], style, label=mode + " " + rate)
    a1.axhline(100, color="grey", lw=0.8, ls=":")
    a1.set(xscale="log", yscale="log", xlabel="loops N", ylabel="CPU µs per loop sample",
           title="CPU per loop sample (goal <= 100 µs)")
    a2.set(xscale="log", yscale="log", xlabel="loops N",
           ylabel="misses per 10^4 samples (0 drawn at 0.1)", title="deadline misses")
    for a in (a1, a2):
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    # Relative to the repository: the generated docs/benchmarks.md must not carry the path of the
    # machine that made it.
    root = os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "..")
    print("\nPNG: %s" % os.path.relpath(os.path.realpath(png), os.path.realpath(root)))


def dds(rows, raw, duration):
    threads, rtt = {}, {}
    for line in open(raw, encoding="utf-8"):
        f = line.split(None, 3)
        if len(f) >= 3 and f[:2] == ["ROW", "threads"]:
            threads[f[2]] = f[3].strip() if len(f) > 3 else ""
        if len(f) >= 3 and f[:2] == ["ROW", "ddsperf"]:
            link = rtt.setdefault(f[2], {})
            for k, v in re.findall(r"(p50|p99|max):([\d. ]*)", line):
                vals = sorted(float(x) for x in v.split())
                if vals:  # median over ddsperf's one-second lines, µs
                    link[k] = vals[len(vals) // 2] if k != "max" else vals[-1]
    print(textwrap.fill(
        "One loop at 1 kHz (paper scenario, compensated, passthrough proxies), process per "
        "node, windows of %s s. Sample → receipt: PacketReceipt.t_received of the control "
        "packet at the actuator − t_s (four channel hops: plant → proxy → controller → proxy → "
        "actuator; over DDS all four are DDS, on loopback). Sample → applied: AppliedControl "
        "stamp − t_s (θT + r_k·T + jitter). Cyclone threads: the scheduling of the "
        "controller's recv/dq/tev threads as ps shows it (FF = SCHED_FIFO, priority); "
        "\"inherited\": NCS_DDS_THREAD_CLASS=default, the node process's SCHED_FIFO "
        "NCS_REALTIME_PRIORITY − 10; \"realtime\": the XML's realtime class at the loop "
        "threads' priority (what a node sets). Delivery: dds/delivery waitset (the reader's "
        "thread) or listener (Cyclone's thread calls the node)." % duration, 100))
    print()
    print("| run | loops ran | misses / 10^4 | sample → receipt p50 / p99 / max (ms) "
          "| sample → applied p50 / p99 (ms) | CPU µs / sample | bare timer p99 (ms) "
          "| Cyclone threads (controller) |")
    print("|---|---|---|---|---|---|---|---|")
    best = None
    for label, r in rows.items():
        s = r.get("scale")
        if not s:
            continue
        t = r.get("timer")
        rcv = s.get("rcv")
        if label.startswith("dds") and rcv and len(rcv) > 2:
            if best is None or rcv[2] < best[1][2]:
                best = (label, rcv, t)
        print("| %s | %s/%s | %s | %s / %s / %s | %s / %s | %s | %s | %s |" % (
            label, s["loops_ran"], s["loops"], s["per1e4"], ms(rcv, 1), ms(rcv, 2), ms(rcv, 3),
            ms(s.get("lat"), 1), ms(s.get("lat"), 2), s["cpu_us_per_sample"],
            "%.3f" % t["p99"] if t else "—", threads.get(label, "—") or "—"))
    print()
    names = {"lo": "loopback, one namespace", "veth": "a veth pair between two network namespaces"}
    for link, r in sorted(rtt.items()):
        if "p50" not in r:
            continue
        print("- Cyclone alone over %s (ddsperf ping/pong, 1 kHz, 128 B, SCHED_FIFO, realtime "
              "threads; median over seconds): round trip p50 %.0f µs, p99 %.0f µs, max %.0f µs; "
              "one hop ≈ %.0f / %.0f µs" % (names.get(link, link), r["p50"], r.get("p99", 0),
                                            r.get("max", 0), r["p50"] / 2, r.get("p99", 0) / 2))
    if rtt:
        print()
    if best is None:
        print("Goal (issue 14) DDS p99 <= 0.5 ms end to end at 1 kHz: not measured")
        return
    label, rcv, t = best
    print("Goal (issue 14) DDS p99 <= 0.5 ms end to end at 1 kHz: %s (best: %s, p99 %.3f ms)\n" % (
        "met" if rcv[2] <= 0.5 else "not met", label, rcv[2]))
    if rcv[2] > 0.5:
        parts = ["p99 − 0.5 ms = %.3f ms" % (rcv[2] - 0.5)]
        if t:
            parts.append("the bare timer's wake-up p99 in the same window %.3f ms (the plant "
                         "samples from such a wake-up; t_s is the ideal instant)" % t["p99"])
        lo = rtt.get("lo", {})
        if "p50" in lo:
            parts.append("four DDS hops at ddsperf's loopback one-hop p50 %.3f ms (p99 %.3f ms; "
                         "serialization, loopback, Cyclone's threads)" % (
                             4 * lo["p50"] / 2000.0, 4 * lo.get("p99", 0) / 2000.0))
        veth = rtt.get("veth", {})
        if "p50" in veth and "p50" in lo:
            parts.append("between two hosts each crossing hop adds the link: over veth one hop "
                         "p50 %.3f ms vs %.3f ms on loopback" % (veth["p50"] / 2000.0,
                                                                 lo["p50"] / 2000.0))
        rest = rcv[2] - (t["p99"] if t else 0) - (4 * lo.get("p99", 0) / 2000.0)
        parts.append("left over after those two (p99 arithmetic, not additive in general) "
                     "%.3f ms: the nodes' side, i.e. the DDS reader's thread or listener handing "
                     "each sample to the node, conversion to and from ROS messages, the "
                     "controller's computation, the proxies' release threads, and the other "
                     "processes' load" % rest)
        if "p50" in lo:
            parts.append("at the median the same path takes %.3f ms, of which four Cyclone hops "
                         "%.3f ms" % (rcv[1], 4 * lo["p50"] / 2000.0))
        print(textwrap.fill("Remaining gap, as measured: " + "; ".join(parts) + ".", 100))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--part", choices=("scale", "dds"), required=True)
    ap.add_argument("--raw", required=True)
    ap.add_argument("--png")
    ap.add_argument("--duration", default="?")
    ap.add_argument("--max-process-loops", type=int, default=20)
    a = ap.parse_args()
    rows, capped = parse(a.raw)
    if a.part == "scale":
        scale(rows, capped, a.png, a.duration, a.max_process_loops)
    else:
        dds(rows, a.raw, a.duration)
    return 0


if __name__ == "__main__":
    sys.exit(main())
