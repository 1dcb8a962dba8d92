#!/usr/bin/python3
"""Consistent mode on the example plant (docs/lab.md): prints figures, asserts nothing.

  tests/bench/bench_cartpole.py [--periods-ms 35,45,60] [--seeds 1,2,3] [--r 0.1]
                                [--push-n 3.0] [--seconds 4.0] [--port 11471] [--work DIR]

For each sampling period T: the cart-pole's linearization (the formulas of ncs_plant's
cartPoleLinearization, M = 1 kg, m = 0.1 kg, l = 0.5 m) discretized by zero-order hold for T,
the delay-free discrete LQR gain for Q = diag(1, 10, 1, 1) and R (Riccati iteration), written as a
scenario like config/cartpole_scenario.yaml (the paper's age chain over {1, 2, 3}). For each seed
(the scenario's seed: the delay proxy's age sequence) and variant, one ROS run: cartpole_node
with a push of --push-n N for 0.1 s, 1 s after its first command, and lab_loop.launch (delay_free:
apply_on_arrival, passthrough; the others: proxy_paper_age.yaml on the control channel, actuator
mode uncompensated, compensated or consistent), --seconds of logged samples. The pole fell when
|phi| of a logged sample exceeds pi/2 (cartpole_node's own "the pole fell"). Prints per T and
variant the falls over the seeds and max |phi| (median and range over the seeds), and the
commands. Uses the ROS master on --port (started here when none answers) and /usr/bin/python3
with Debian's python3-numpy and python3-yaml only.
"""
import argparse
import csv
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import yaml

VARIANTS = ["delay_free", "uncompensated", "compensated", "consistent"]
FELL_RAD = math.pi / 2


def linearization(M=1.0, m=0.1, l=0.5, g=9.81):
    """dx/dt = A x + B u at the upright rest, x = [p, phi, p_dot, phi_dot] (cartpole.cpp)."""
    total = M + m
    den = l * (4.0 / 3.0 - m / total)
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    A[3, 1] = g / den
    A[2, 1] = -m * l * A[3, 1] / total
    B = np.zeros((4, 1))
    B[3, 0] = -1.0 / (total * den)
    B[2, 0] = (1.0 - m * l * B[3, 0]) / total
    return A, B


def expm(X):
    """Matrix exponential by scaling and squaring of a Taylor series (small, well-scaled X)."""
    s = max(0, int(math.ceil(math.log2(max(np.abs(X).sum(axis=1).max(), 1e-300)))) + 1)
    Y = X / 2.0**s
    E, term = np.eye(len(X)), np.eye(len(X))
    for i in range(1, 30):
        term = term @ Y / i
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def zero_order_hold(A, B, T):
    n, q = B.shape
    blk = np.zeros((n + q, n + q))
    blk[:n, :n], blk[:n, n:] = A * T, B * T
    e = expm(blk)
    return e[:n, :n], e[:n, n:]


def dlqr(A, B, Q, R):
    P = Q.copy()
    for _ in range(100000):
        K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
        P_next = Q + A.T @ P @ (A - B @ K)
        if np.max(np.abs(P_next - P)) < 1e-12 * max(1.0, np.max(np.abs(P))):
            return K
        P = P_next
    raise RuntimeError("Riccati iteration did not converge")


def scenario_yaml(base, T, K, Ad, Bd, seed, steps):
    s = dict(base)
    s["name"] = "cart-pole bench: T = %g ms, seed %d (tests/bench/bench_cartpole.py)" % (
        T * 1e3, seed)
    s["sampling_period_s"] = T
    s["steps"] = steps
    s["seed"] = seed
    s["plant"] = dict(base["plant"])
    s["plant"]["A"] = [[float("%.10g" % v) for v in row] for row in Ad]
    s["plant"]["B"] = [[float("%.10g" % v) for v in row] for row in Bd]
    s["controller"] = dict(base["controller"])
    s["controller"]["K"] = [[float("%.10g" % v) for v in row] for row in K]
    return s


def master_up(env):
    return subprocess.run(["rosparam", "list"], env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL, timeout=20).returncode == 0


def stop(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def run_once(env, scenario_file, variant, out_dir, push_n, timeout_s, log):
    cart = ["rosrun", "ncs_plant", "cartpole_node", "_disturbance_force_n:=%g" % push_n,
            "_disturbance_after_s:=1.0"]
    launch = ["roslaunch", "ncs_launch", "lab_loop.launch", "scenario:=" + scenario_file,
              "output_dir:=" + out_dir, "logger_timeout_s:=%g" % timeout_s]
    if variant == "delay_free":
        launch += ["variant:=delay_free", "apply_on_arrival:=true"]
    else:
        launch += ["mode:=" + variant, "proxy_control_config:=" + os.path.join(
            env["NCS_CONFIG"], "proxy_paper_age.yaml")]
    os.makedirs(out_dir, exist_ok=True)
    with open(log, "w") as f:
        c = subprocess.Popen(cart, env=env, stdout=f, stderr=subprocess.STDOUT)
        time.sleep(1.0)
        l = subprocess.Popen(launch, env=env, stdout=f, stderr=subprocess.STDOUT)
        # roslaunch itself can take tens of seconds to start the nodes on a loaded machine.
        deadline = time.time() + timeout_s + 120
        summary = os.path.join(out_dir, "summary.csv")
        while time.time() < deadline and not os.path.exists(summary) and l.poll() is None:
            time.sleep(0.5)
        time.sleep(0.5)  # the logger writes summary.csv last
        stop(l)
        stop(c)
    return cart, launch


def max_phi(traj):
    with open(traj) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None, 0
    return max(abs(float(r["x2"])) for r in rows), len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--periods-ms", default="35,45,60")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--r", type=float, default=0.1, help="LQR input weight R (Q = diag(1,10,1,1))")
    ap.add_argument("--push-n", type=float, default=3.0)
    ap.add_argument("--seconds", type=float, default=4.0, help="logged seconds per run")
    ap.add_argument("--port", type=int, default=11471)
    ap.add_argument("--work", default="/tmp/ncs_bench_cartpole")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    a = ap.parse_args()
    periods = [float(p) * 1e-3 for p in a.periods_ms.split(",")]
    seeds = [int(s) for s in a.seeds.split(",")]
    variants = a.variants.split(",")
    for v in variants:
        if v not in VARIANTS:
            sys.exit("bench_cartpole: unknown variant '%s' (%s)" % (v, ", ".join(VARIANTS)))

    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://localhost:%d" % a.port
    config = subprocess.run(["rospack", "find", "ncs_compensation"], env=env, check=True,
                            capture_output=True, text=True).stdout.strip() + "/config"
    env["NCS_CONFIG"] = config
    with open(os.path.join(config, "cartpole_scenario.yaml")) as f:
        base = yaml.safe_load(f)
    core = None
    if not master_up(env):
        core = subprocess.Popen(["roscore", "-p", str(a.port)], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if master_up(env):
                break
            time.sleep(0.2)

    Ac, Bc = linearization()
    Ad50, Bd50 = zero_order_hold(Ac, Bc, 0.05)
    check = max(np.max(np.abs(Ad50 - np.array(base["plant"]["A"]))),
                np.max(np.abs(Bd50 - np.array(base["plant"]["B"]))))
    print("zero-order hold at T = 50 ms vs config/cartpole_scenario.yaml: max |difference| %.1e"
          % check)
    Q, R = np.diag([1.0, 10.0, 1.0, 1.0]), np.array([[a.r]])
    results = {}
    example = None
    try:
        for T in periods:
            Ad, Bd = zero_order_hold(Ac, Bc, T)
            K = dlqr(Ad, Bd, Q, R)
            steps = int(math.ceil(a.seconds / T))
            print("T = %g ms: K = %s, %d logged samples" % (T * 1e3, np.array2string(
                K[0], precision=4, separator=", "), steps))
            sys.stdout.flush()
            for seed in seeds:
                d = os.path.join(a.work, "T%g" % (T * 1e3), "seed%d" % seed)
                os.makedirs(d, exist_ok=True)
                sf = os.path.join(d, "scenario.yaml")
                with open(sf, "w") as f:
                    yaml.safe_dump(scenario_yaml(base, T, K, Ad, Bd, seed, steps), f,
                                   default_flow_style=None, sort_keys=False)
                for v in variants:
                    out = os.path.join(d, v)
                    cmds = run_once(env, sf, v, out, a.push_n, a.seconds + 20,
                                    os.path.join(d, v + ".log"))
                    if example is None or v == "consistent" and len(example) < 2:
                        example = (example or ()) + (cmds,)
                    traj = os.path.join(out, v, "trajectory.csv")
                    phi, rows = max_phi(traj) if os.path.exists(traj) else (None, 0)
                    results[(T, v, seed)] = (phi, rows)
                    print("  seed %d %-13s max|phi| %s rad, %d rows" % (
                        seed, v, "-" if phi is None else "%.3f" % phi, rows))
                    sys.stdout.flush()
    finally:
        if core is not None:
            stop(core)

    print()
    print("| T | " + " | ".join(variants) + " |")
    print("|---|" + "---|" * len(variants))
    for T in periods:
        cells = []
        for v in variants:
            phis = [results[(T, v, s)][0] for s in seeds]
            got = sorted(p for p in phis if p is not None)
            fell = sum(1 for p in got if p > FELL_RAD)
            missing = len(phis) - len(got)
            if not got:
                cells.append("no results")
                continue
            med = got[len(got) // 2]
            cell = "%d/%d fell, max abs(phi) %.3f (%.3f-%.3f)" % (fell, len(got), med, got[0],
                                                                   got[-1])
            if missing:
                cell += ", %d runs without results" % missing
            cells.append(cell)
        print("| %g ms | " % (T * 1e3) + " | ".join(cells) + " |")
    print()
    print("fell: abs(phi) > pi/2 rad at a logged sample; max abs(phi), rad: median (min-max) over"
          " seeds %s;" % a.seeds)
    print("LQR Q = diag(1, 10, 1, 1), R = %g; push %g N for 0.1 s, 1 s after the first command;"
          % (a.r, a.push_n))
    print("results and logs in %s. Each run (e.g. the first and a consistent one):" % a.work)
    for cart, launch in example or ():
        print("  " + " ".join(cart) + " &")
        print("  " + " ".join(launch))


if __name__ == "__main__":
    main()
