"""Writes DIR/report.md from DIR/runs.jsonl: one table row per run (the last record of each
solver / variant / case / resolution), every recorded scalar field and the accuracy measures, a
chart of the surge front x_front/a against T for every dam-break run (front.png), the error
against the cost of every dam-break run (pareto.png: front RMS off the converged interFoam front
against wall seconds per simulated second, one series per solver and variant, log axes), the
cost against the resolution with each series' fitted exponent (cost.png) and, when there are
Lobovsky runs, their sensor pressures (lobovsky_sensors.png).

    python benchmarks/peers/report.py DIR
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402

# The table's columns: (record field, heading); measures follow, one column each.
COLUMNS = [
    ("label", "solver"), ("variant", "variant"), ("resolution", "res."), ("particles", "particles/cells"),
    ("status", "status"), ("steps", "steps"), ("mean_dt", "mean dt [s]"), ("setup_wall_s", "set-up [s]"),
    ("loop_wall_s", "loop [s]"), ("wall_s_per_sim_s", "wall s / sim s"), ("point_steps_per_s", "point-steps/s"),
    ("peak_memory_mb", "peak mem [MB]"), ("peak_memory_tree_mb", "peak mem, tree [MB]"), ("threads", "threads"),
    ("time_reached", "t reached [s]"), ("left_tank", "left tank"), ("nan", "NaN"),
    ("load_average_before", "load before"), ("load_average_after", "load after"),
]
MEASURES = {
    "dam_break": ["x_front_T1", "x_front_T2", "x_front_T3", "x_front_final", "height_T1", "height_T2",
                  "height_final", "converged_front_rms", "converged_front_bulk_rms", "converged_height_rms", "martin_moyce_rms",
                  "max_sample_gap_T"],
    "lobovsky": ["sensor1_peak_Pa", "sensor1_t_peak_s", "sensor1_impulse_Pa_s", "sensor2_peak_Pa",
                 "sensor2_t_peak_s", "sensor2_impulse_Pa_s", "sensor2_inside_band_fraction"],
}
CASE_TITLES = {
    "dam_break": "Dam break, column a x 2a in a 4a x 4a tank, to T = t sqrt(2g/a) = 3.2",
    "lobovsky": "Lobovsky et al. 2014, H = 300 mm, 2D, to t = 0.6 s (sensors 1 and 2, window 0.35-0.6 s)",
}


def load(out: Path) -> list:
    recs = {}
    for r in harness.read_jsonl(out / "runs.jsonl"):  # the last record of a run wins
        recs[(r.get("solver"), r.get("variant"), r.get("case"), r.get("resolution"))] = r
    return list(recs.values())


def fmt(v) -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if math.isnan(v):
            return "NaN"
        if v == 0:
            return "0"
        a = abs(v)
        return f"{v:.3g}" if 1e-3 <= a < 1e5 else f"{v:.2e}"
    return str(v).replace("|", "\\|")


def table(recs: list, case: str) -> list:
    mcols = MEASURES[case]
    head = [h for _, h in COLUMNS] + mcols
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    res_order = {"5k": 0, "20k": 1, "80k": 2, "10mm": 0, "5mm": 1}
    for r in sorted(recs, key=lambda r: (res_order.get(r.get("resolution"), 9), r.get("solver"), r.get("variant"))):
        m = r.get("measures") or {}
        cells = [fmt(r.get(k)) for k, _ in COLUMNS] + [fmt(m.get(k)) for k in mcols]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def chart_front(recs: list, out: Path) -> Path | None:
    runs = [r for r in recs if r.get("case") == "dam_break" and (r.get("series") or {}).get("T")]
    if not runs:
        return None
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 5.5))
    ax = fig.subplots()
    styles = {"5k": ":", "20k": "--", "80k": "-"}
    for r in sorted(runs, key=lambda r: (r["solver"], r["resolution"])):
        s = r["series"]
        lab = f"{r['label']} {r['resolution']}" + ("" if r["variant"] == "default" else f" [{r['variant']}]")
        if r["status"] != "ok":
            lab += f" ({r['status']})"
        ax.plot(s["T"], s["x_front_over_a"], styles.get(r["resolution"], "-"), lw=1.2, label=lab)
    try:
        from greenwater.validation import reference as ref
        Tr, Zr = ref.martin_moyce_surge_front()
        ax.plot(Tr, Zr, "ko", ms=4, label="Martin & Moyce 1952 (table 2)")
        from greenwater.validation import cases as validation_cases

        c = validation_cases.converged_reference("interFoam")
        ax.plot(c["T"], c["front"], "k-", lw=2.5, alpha=0.35, label="converged: interFoam 320² cells")
    except Exception:  # noqa: BLE001 - the chart is still useful without the experiment
        pass
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("x_front / a")
    ax.set_xlim(0, 3.3)
    ax.set_ylim(0.9, 4.2)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2, loc="upper left")
    ax.set_title("Dam break surge front, 2D, a = 1 m, tank 4a x 4a")
    path = out / "front.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    return path


def _series(recs: list) -> dict:
    """Dam-break runs that ended ok with a measured cost and error, grouped by solver and variant."""
    groups = {}
    for r in recs:
        m = r.get("measures") or {}
        if (r.get("case") != "dam_break" or r.get("status") != "ok" or not r.get("wall_s_per_sim_s")
                or m.get("converged_front_rms") is None or not r.get("particles")):
            continue
        name = r["label"] + ("" if r.get("variant") == "default" else f" [{r['variant']}]")
        groups.setdefault(name, []).append(r)
    return {k: sorted(v, key=lambda r: r["particles"]) for k, v in groups.items()}


def cost_exponent(particles, cost) -> float | None:
    """Least-squares slope of log(cost) against log(particles); None with fewer than two sizes."""
    import numpy as np

    n = np.log(np.asarray(particles, float))
    if len(set(n.tolist())) < 2:
        return None
    return float(np.polyfit(n, np.log(np.asarray(cost, float)), 1)[0])


def chart_pareto(recs: list, out: Path) -> Path | None:
    """Error against cost: every solver's default series with its bulk front too, and
    greenwater's knob variants as thinner lines of their own colour (legend beside the axes)."""
    groups = _series(recs)
    if not groups:
        return None
    from matplotlib import colormaps
    from matplotlib.figure import Figure

    fig = Figure(figsize=(12, 6))
    ax = fig.subplots()
    colours = colormaps["tab20"].colors
    for k, (name, runs) in enumerate(sorted(groups.items(), key=lambda g: ("[" in g[0], g[0]))):
        variant = "[" in name
        x = [r["wall_s_per_sim_s"] for r in runs]
        y = [r["measures"]["converged_front_rms"] for r in runs]
        colour = colours[(2 * k) % 20 if k < 10 else (2 * k + 1) % 20]
        ax.loglog(x, y, "o-", color=colour, lw=1.0 if variant else 2.2, ms=4 if variant else 7,
                  label=name + ("" if variant else " (foremost particle)"))
        for r, xi, yi in zip(runs, x, y):
            ax.annotate(r["resolution"], (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=7)
        bulk = [(xi, r["measures"].get("converged_front_bulk_rms")) for r, xi in zip(runs, x)]
        bulk = [(xi, yi) for xi, yi in bulk if yi is not None]
        if bulk and not variant:
            ax.loglog(*zip(*bulk), "s--", color=colour, mfc="none", label=name + " (bulk front)")
    ax.set_xlabel("wall seconds per simulated second (same machine, same harness run)\n"
                  "foremost particle: spray included; bulk front: the last bottom bin at least half full, "
                  "as interFoam's cells", fontsize=8)
    ax.set_ylabel("front x/a: RMS off the converged interFoam 320² front, T = 0.4-2.8")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("Dam break 2D: error against cost (lower left is better)")
    path = out / "pareto.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    return path


def chart_cost(recs: list, out: Path) -> tuple[Path | None, dict]:
    groups = _series(recs)
    if not groups:
        return None, {}
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.5))
    left, right = fig.subplots(1, 2)
    exponents = {}
    for name, runs in sorted(groups.items()):
        n = [r["particles"] for r in runs]
        w = [r["wall_s_per_sim_s"] for r in runs]
        p = exponents[name] = cost_exponent(n, w)
        left.loglog(n, w, "o-", label=name + ("" if p is None else f" (N^{p:.2f})"))
        right.semilogx(n, [r["point_steps_per_s"] for r in runs], "o-", label=name)
    left.set_xlabel("particles (cells)")
    left.set_ylabel("wall seconds per simulated second")
    left.set_title("Cost against resolution, fitted exponent")
    right.set_xlabel("particles (cells)")
    right.set_ylabel("point-steps per second")
    right.set_title("Throughput")
    right.set_ylim(bottom=0)
    for ax in (left, right):
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    path = out / "cost.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    return path, exponents


def chart_lobovsky(recs: list, out: Path) -> Path | None:
    runs = [r for r in recs if r.get("case") == "lobovsky" and (r.get("series") or {}).get("t")]
    if not runs:
        return None
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4.5))
    axes = fig.subplots(1, 2)
    try:
        from greenwater.validation import reference as ref
        for k, ax in ((1, axes[0]), (2, axes[1])):
            te, pe = ref.lobovsky_pressure(k)
            ax.plot(te, pe, color="0.6", lw=0.6, label="experiment (one realisation)")
        tb, med, lo, hi = ref.lobovsky_sensor2_band()
        axes[1].fill_between(tb, lo, hi, color="0.85", label="experiment 2.5-97.5 %")
    except Exception:  # noqa: BLE001
        pass
    for r in sorted(runs, key=lambda r: (r["solver"], r["resolution"])):
        s = r["series"]
        lab = f"{r['label']} {r['resolution']}" + ("" if r["status"] == "ok" else f" ({r['status']})")
        axes[0].plot(s["t"], s["p1"], lw=0.8, label=lab)
        axes[1].plot(s["t"], s["p2"], lw=0.8, label=lab)
    for k, ax in ((1, axes[0]), (2, axes[1])):
        ax.set_xlim(0.3, 0.6)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("p [Pa]")
        ax.set_title(f"Lobovsky H = 300 mm, sensor {k}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    path = out / "lobovsky_sensors.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    return path


def write_report(out) -> Path:
    out = Path(out)
    recs = load(out)
    lines = ["# Peer comparison", "",
             f"{len(recs)} runs from `runs.jsonl` (the last record of each solver / variant / case / resolution). "
             "Loop time excludes set-up; point-steps/s = particles (cells) x loop steps / loop wall time; "
             "peak memory is the child's own peak RSS (the tree's includes the processes it waited for, "
             "e.g. compilers); threads: OMP_NUM_THREADS (MPI ranks for interFoam); load: the machine's 1-minute "
             "load average before and after the run (above 2 on 2 cores, other work shared the CPUs and the "
             "timings are pessimistic). "
             "Front: the largest x of any fluid particle; height: the largest y of the fluid within 0.05 a "
             "of the back wall. Pressure: greenwater's own probe; SPH solvers: the Wendland-weighted average "
             "of the fluid particles' pressures within 2 spacings of the sensor.", ""]
    for case in ("dam_break", "lobovsky"):
        rc = [r for r in recs if r.get("case") == case]
        if not rc:
            continue
        lines += [f"## {CASE_TITLES[case]}", ""] + table(rc, case) + [""]
        if case == "dam_break":
            p = chart_front(recs, out)
            if p:
                lines += [f"![surge front]({p.name})", ""]
            p = chart_pareto(recs, out)
            if p:
                lines += [f"![error against cost]({p.name})", ""]
            p, exponents = chart_cost(recs, out)
            if p:
                fitted = ", ".join(f"{k} N^{v:.2f}" for k, v in sorted(exponents.items()) if v is not None)
                lines += [f"![cost against resolution]({p.name})", "",
                          "Cost exponents (wall-s per simulated s against particles): " + (fitted or "need two sizes"), ""]
        else:
            p = chart_lobovsky(recs, out)
            if p:
                lines += [f"![sensor pressures]({p.name})", ""]
        bad = [r for r in rc if r.get("status") != "ok"]
        if bad:
            lines += ["### Runs that did not end ok", ""]
            for r in bad:
                tail = (r.get("error_tail") or "").strip()
                lines += [f"**{r.get('label')} {r.get('resolution')} ({r.get('variant')}): {r.get('status')}**", "",
                          "```", tail[-1500:], "```", ""]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: report.py DIR")
    print(write_report(sys.argv[1]))
