#!/usr/bin/python3
"""ncs_plots: the report of a run (docs/reports.md) from the results contract only.

Reads <results>/summary.csv, <results>/<loop>/{trajectory,ages,proxy_events}.csv for every loop
summary.csv names (the paper's delay_free, uncompensated, compensated, the consistent actuator's
consistent (docs/consistent.md), or loops by namespace such as
lab/robot1, whose roles loops.csv gives), the scenario
YAML (configured P^r), fit.yaml and stability*.yaml when given, and writes into --out the PNG plots
and summary.md embedding them. Headless (matplotlib Agg). Missing optional inputs are named in
summary.md, never replaced by numbers. Exit codes: 0 written, 3 bad input (named), 4 I/O.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

VARIANTS = ["delay_free", "uncompensated", "compensated", "consistent"]
COLORS = {"delay_free": "tab:green", "uncompensated": "tab:red", "compensated": "tab:blue",
          "consistent": "tab:purple"}
# Loops by other names get these in summary.csv order.
PALETTE = ["tab:orange", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]
DPI = 80


class InputError(Exception):
    pass


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    return rows


def number(row, key, path, line):
    try:
        return float(row[key])
    except (KeyError, TypeError, ValueError):
        raise InputError(f"{path}:{line}: column '{key}' value {row.get(key)!r} is not a number")


def column(rows, key, path):
    return [number(r, key, path, i + 2) for i, r in enumerate(rows)]


def read_yaml(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})")
    except yaml.YAMLError as e:
        raise InputError(f"{path}: not YAML ({e})")


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return name


def plot_signals(results, out, trajectories):
    """Figs. 3-5 of the paper: x1, x2 and y against k, every loop (the paper's three and the
    consistent one), with the set-point."""
    names = []
    any_rows = next(iter(trajectories.values()))
    header = list(any_rows[0].keys()) if any_rows else []
    signals = [c for c in header if c.startswith("x")] + [c for c in header if c.startswith("y")]
    for signal in signals:
        fig, ax = plt.subplots(figsize=(7, 3.2))
        for v, rows in trajectories.items():
            path = os.path.join(results, v, "trajectory.csv")
            ax.plot(column(rows, "k", path), column(rows, signal, path), color=color(v), lw=1.2, label=v)
        if signal.startswith("y"):
            sp = "setpoint" if "setpoint" in header else "setpoint" + signal[1:]
            rows = next(iter(trajectories.values()))
            ax.step(column(rows, "k", "trajectory.csv"), column(rows, sp, "trajectory.csv"), where="post",
                    color="black", ls="--", lw=1, label="set-point")
        ax.set_xlabel("k")
        ax.set_ylabel(signal)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        names.append(save(fig, out, f"{signal}.png"))
    return names


_colors = {}


def color(loop):
    """Fixed colours for the four variants, the palette for loops by other names."""
    if loop in COLORS:
        return COLORS[loop]
    return _colors.setdefault(loop, PALETTE[len(_colors) % len(PALETTE)])


def read_roles(results, loops):
    """loop -> role from loops.csv (written by the ROS logger); else a loop's name is its role."""
    path = os.path.join(results, "loops.csv")
    roles = {v: v for v in loops if v in VARIANTS}
    if os.path.exists(path):
        for i, r in enumerate(read_csv(path)):
            if r.get("role") not in VARIANTS:
                raise InputError(f"{path}:{i + 2}: role {r.get('role')!r} is not one of {VARIANTS}")
            roles[r.get("loop")] = r["role"]
    unknown = [v for v in loops if v not in roles]
    if unknown:
        raise InputError(f"{os.path.join(results, 'summary.csv')}: loop {unknown[0]!r} is not one of {VARIANTS} "
                         f"and {path} gives no role for it")
    return roles


def plot_ages(results, out, ages, roles):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3), gridspec_kw={"width_ratios": [3, 1]})
    for v, rows in ages.items():
        if roles[v] == "delay_free":
            continue
        path = os.path.join(results, v, "ages.csv")
        a1.step(column(rows, "k", path), column(rows, "age", path), where="post", color=color(v), lw=1, label=v)
    compensated = [v for v in ages if roles[v] == "compensated"]
    rows = ages[compensated[0]] if compensated else next(iter(ages.values()))
    values = [int(a) for a in column(rows, "age", "ages.csv")]
    bins = range(min(values), max(values) + 2)
    a2.hist(values, bins=bins, align="left", rwidth=0.8, color="tab:blue")
    a2.set_xticks(list(bins)[:-1])
    a1.set_xlabel("k")
    a1.set_ylabel("age r_k")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a2.set_xlabel("age (compensated)")
    a2.set_ylabel("count")
    return save(fig, out, "ages.png")


def stamp(text):
    sec, _, nsec = text.partition(".")
    return int(sec) + int(nsec or 0) * 1e-9


def proxy_delays(results, loops):
    """Realized t_out - t_in per loop and stream, in ms, for the packets released."""
    delays = {}
    for v in loops:
        path = os.path.join(results, v, "proxy_events.csv")
        if not os.path.exists(path):
            continue
        for i, r in enumerate(read_csv(path)):
            if r["t_out"] in ("0.000000000", "0"):
                continue
            try:
                d = (stamp(r["t_out"]) - stamp(r["t_in"])) * 1e3
            except ValueError:
                raise InputError(f"{path}:{i + 2}: t_in/t_out {r['t_in']!r}/{r['t_out']!r} are not sec.nsec stamps")
            delays.setdefault((v, r["stream"]), []).append(d)
    return delays


def plot_delays(out, delays):
    if not delays:
        return None
    fig, ax = plt.subplots(figsize=(7, 3))
    labels = sorted(delays)
    ax.boxplot([delays[k] for k in labels], vert=False, labels=[f"{v}/{s}" for v, s in labels])
    ax.set_xlabel("realized delay t_out - t_in [ms]")
    ax.grid(alpha=0.3)
    return save(fig, out, "proxy_delays.png")


def heat(ax, matrix, states, title, lower=None, upper=None):
    ax.imshow(matrix, vmin=0, vmax=1, cmap="Blues")
    for i, row in enumerate(matrix):
        for j, p in enumerate(row):
            text = f"{p:.3f}"
            if lower is not None:
                text += f"\n[{lower[i][j]:.2f}, {upper[i][j]:.2f}]"
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color="white" if p > 0.6 else "black")
    ax.set_xticks(range(len(states)), [str(s) for s in states])
    ax.set_yticks(range(len(states)), [str(s) for s in states])
    ax.set_xlabel("to age")
    ax.set_ylabel("from age")
    ax.set_title(title, fontsize=9)


def plot_chains(out, scenario, fit):
    delay = (scenario or {}).get("delay") or {}
    panels = []
    if "transition_matrix" in delay:
        panels.append(("configured P^r (scenario)", delay["transition_matrix"], delay["states"], None, None))
    if fit:
        panels.append((f"fitted ({fit.get('confidence', '?')} intervals)", fit["transition_matrix"], fit["states"],
                       fit.get("ci_lower"), fit.get("ci_upper")))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 3.6))
    axes = axes if len(panels) > 1 else [axes]
    for ax, (title, m, states, lo, up) in zip(axes, panels):
        heat(ax, m, states, title, lo, up)
    return save(fig, out, "transition_matrix.png")


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def fit_section(fit, path, scenario, results, roles):
    if not fit:
        compensated = [v for v, r in roles.items() if r == "compensated"] or ["compensated"]
        source = os.path.join(results, compensated[0], "trajectory.csv")
        return [f"No fit: `{path}` does not exist "
                f"(`ncs fit --input {source} --structure age --output {path}`)."]
    states = fit["states"]
    conf = (scenario or {}).get("delay", {})
    rows = []
    for i, s in enumerate(states):
        for j, t in enumerate(states):
            cfg = ""
            if conf.get("states") == states:
                cfg = conf["transition_matrix"][i][j]
            rows.append([s, t, f"{fit['transition_matrix'][i][j]:.4f}",
                         f"[{fit['ci_lower'][i][j]:.4f}, {fit['ci_upper'][i][j]:.4f}]", cfg, fit["counts"][i][j]])
    source = fit.get("input")
    if isinstance(source, dict):
        source = f"{source.get('path')} ({source.get('kind')}, {source.get('column') or source.get('topic')})"
    return [f"From `{path}` ({fit.get('n_samples')} samples, {fit.get('n_transitions')} transitions, "
            f"structure {fit.get('structure')}, input `{source}`).", "",
            markdown_table(["from", "to", "fitted", f"{fit.get('confidence')} interval", "configured", "n"], rows)]


def stability_section(label, data, path):
    if data is None:
        return [f"- {label}: not available (`{path}` does not exist)"]
    lmi = data.get("lmi") or {}
    gamma = lmi.get("robustness_gamma")
    # check_stability --compare-modes: the compensated (derived) and the consistent loop.
    modes = [f"  - {m.get('formulation')} loop: mean-square radius {m.get('ms_radius_nominal')} "
             f"({'stable' if m.get('ms_stable_nominal') else 'NOT stable'}), (18) {m.get('lmi_status')}"
             for m in data.get("modes_compared") or []]
    # check_stability --cost: J per sample of each loop (inf: not mean-square stable).
    cost = data.get("cost") or {}
    weights = data.get("cost_weights") or {}
    if cost:
        modes.append("  - expected cost E[x'Qx + u'Ru] per sample (nominal plant, process noise W = "
                     f"{weights.get('W')}, Q = {weights.get('Q')}, R = {weights.get('R')}): " +
                     ", ".join(f"{k} {float(v):.6g}" for k, v in cost.items()))
    return [f"- {label} (`{os.path.basename(path)}`, chain: {data.get('chain')}): nominal mean-square "
            f"**{'stable' if data.get('ms_stable_nominal') else 'NOT stable'}** (radius "
            f"{data.get('ms_radius_nominal')}); robust stability by LMI (18) "
            f"**{'certified' if data.get('stable') else 'NOT certified'}** ({lmi.get('status')}, margin t* = "
            f"{lmi.get('margin')}); robustness gamma {gamma if gamma is not None else 'not computed'}"] + modes


def actuator_flags_section(ages):
    """Per loop, how many instants of ages.csv the actuator flagged (ROS runs only; the columns
    clipped and safe_state exist since the run logger writes them)."""
    flags = ["held", "deadline_miss", "clipped", "safe_state"]
    rows = []
    for loop, records in ages.items():
        if not records or any(f not in records[0] for f in flags):
            continue
        rows.append([loop, len(records)] + [sum(1 for r in records if r[f] != "0") for f in flags])
    if not rows:
        return []
    return ["Instants the actuator flagged (ages.csv, warm-up included):", "",
            markdown_table(["loop", "instants"] + flags, rows), ""]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--results", required=True, help="results contract directory")
    p.add_argument("--out", required=True, help="where the PNGs and summary.md go")
    p.add_argument("--scenario", help="scenario YAML (configured P^r)")
    p.add_argument("--fit", help="fit.yaml of fit_delay_chain")
    p.add_argument("--stability", action="append", default=[], metavar="LABEL=FILE",
                   help="stability YAML of check_stability, e.g. 'paper chain=stability.yaml' (repeatable)")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    summary_path = os.path.join(a.results, "summary.csv")
    summary = read_csv(summary_path)
    variants = [r["variant"] for r in summary]
    roles = read_roles(a.results, variants)
    trajectories = {v: read_csv(os.path.join(a.results, v, "trajectory.csv")) for v in variants}
    # ages.csv (k = -W..N-1) is written by the ROS loop; the offline simulator's results have the
    # ages of k = 0..N-1 in trajectory.csv only, which is then what the age plot shows (and says).
    ages, ages_source = {}, "ages.csv"
    for v in variants:
        path = os.path.join(a.results, v, "ages.csv")
        if os.path.exists(path):
            ages[v] = read_csv(path)
        else:
            ages[v], ages_source = trajectories[v], "trajectory.csv (no ages.csv: k = 0..N-1 only)"
    scenario = read_yaml(a.scenario) if a.scenario else None
    fit = read_yaml(a.fit) if a.fit and os.path.exists(a.fit) else None

    plots = plot_signals(a.results, a.out, trajectories)
    plots.append(plot_ages(a.results, a.out, ages, roles))
    delays = proxy_delays(a.results, variants)
    delay_plot = plot_delays(a.out, delays)
    chain_plot = plot_chains(a.out, scenario, fit)

    md = [f"# Report: {scenario.get('name') if scenario else a.results}", "",
          f"Results: `{a.results}`" + (f", scenario `{a.scenario}`" if a.scenario else ""), "",
          "## Metrics", "", markdown_table(list(summary[0].keys()), [list(r.values()) for r in summary]), "",
          "## Trajectories (the paper's Figs. 3-5)", ""]
    md += [f"![{n}]({n})" for n in plots[:-1]]
    md += ["", "## Ages", "", f"From {ages_source}.", "", f"![ages]({plots[-1]})", ""]
    md += actuator_flags_section(ages)
    md += ["## Proxies' realized delays", ""]
    if delay_plot:
        rows = [[f"{v}/{s}", len(d), f"{min(d):.3f}", f"{sum(d) / len(d):.3f}", f"{max(d):.3f}"]
                for (v, s), d in sorted(delays.items())]
        md += [markdown_table(["proxy stream", "released", "min ms", "mean ms", "max ms"], rows), "",
               f"![proxy delays]({delay_plot})"]
    else:
        md += ["No proxy_events.csv with released packets."]
    md += ["", "## Delay chain: fitted and configured", ""] + fit_section(fit, a.fit, scenario, a.results, roles)
    if chain_plot:
        md += ["", f"![transition matrix]({chain_plot})"]
    md += ["", "## Stability verdicts", ""]
    for item in a.stability:
        label, _, path = item.rpartition("=")
        data = read_yaml(path) if os.path.exists(path) else None
        md += stability_section(label or path, data, path)
    if not a.stability:
        md += ["No stability results given (`ncs stability --output stability.yaml`)."]
    with open(os.path.join(a.out, "summary.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"ncs_plots: wrote {os.path.join(a.out, 'summary.md')} and {len(plots) + bool(delay_plot) + bool(chain_plot)} plots")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except InputError as e:
        print(f"ncs_plots: error: {e}", file=sys.stderr)
        sys.exit(3)
    except OSError as e:
        print(f"ncs_plots: error: {e}", file=sys.stderr)
        sys.exit(4)
