"""The stability map: greenwater and its peers on the peers' dam break over time step x resolution x
initial disorder, where each run stays stable, and how its error grows. See README.md beside this
file.

    python benchmarks/peers/stability.py [--solvers greenwater,dfsph,iisph,pbf,wcsph]
        [--cfl 0.25,0.5,1,2,4] [--resolutions 1k,5k,20k] [--disorder 0,0.2] [--output DIR]
    python benchmarks/peers/stability.py --report-only [--output DIR]

The time step is fixed for every solver, so that one axis means the same for all: the Courant
number C = dt U / spacing with U = 2 sqrt(2 g a) (Ritter's front speed for the column's height
2a, the fastest the water moves), dt = C spacing / U. greenwater runs with
``integration.time_step.mode = "fixed"``; SPlisHSPlasH with ``cflMethod = 0`` and
``timeStepSize = dt``. The initial disorder moves each particle's coordinates by a uniform random
amount in [-x, x] spacings (seed 1): greenwater's ``fluid.initial_disorder``; SPlisHSPlasH's
positions are moved in its buffers after its first step.

A run is classed
* ``stable``: finished, no particle more than a spacing outside the tank, no non-finite value,
  the fluid volume within 1 % throughout (greenwater's measured volume; the SPH solvers conserve
  mass by construction and their volume is not measured), and no spurious front: the foremost
  particle never more than ``JET`` a off the converged interFoam front over T = 0.4-2.8;
* ``spurious front``, ``volume``: finished, but that check failed;
* ``blew_up``, ``crashed``, ``timeout``: as in the peer harness (harness.execute).

Records go to DIR/stability.jsonl (a second call skips the runs already there); the report to
DIR/stability.md and DIR/stability.png (one panel per solver and disorder: C across, resolution
up, each cell coloured by its class and labelled with the front's RMS off the converged front).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402

DEFAULT_OUTPUT = harness.ROOT / "results" / "stability"
SPLISHSPLASH = ("dfsph", "iisph", "pbf", "wcsph")
SOLVERS = ("greenwater",) + SPLISHSPLASH
#: spacing by label, a = 1 m (1k: 1 250 particles in the column, 5k: 5 000, 20k: 20 000)
RESOLUTIONS = {"1k": 1 / 25, "5k": 1 / 50, "20k": 1 / 100}
JET = 0.3  # a: the largest distance of the foremost particle from the converged front of a stable run
VOLUME = 0.01  # the largest relative volume change of a stable run
CLASSES = ("stable", "spurious front", "volume", "blew_up", "crashed", "timeout", "failed_to_install")
COLOURS = {"stable": "#4caf50", "spurious front": "#ffb300", "volume": "#ff7043", "blew_up": "#d32f2f",
           "crashed": "#7b1fa2", "timeout": "#9e9e9e", "failed_to_install": "#eeeeee"}


def speed(case: dict) -> float:
    """U = 2 sqrt(g 2a): Ritter's front speed, the fastest the dam break's water moves."""
    return 2.0 * math.sqrt(case["gravity"] * case["column"][1])


def run_spec(solver: str, cfl: float, spacing: float, disorder: float, case: dict):
    """(greenwater settings, spec_extra, dt) of one map point."""
    dt = cfl * spacing / speed(case)
    if solver == "greenwater":
        settings = {"integration": {"time_step": {"mode": "fixed", "fixed": dt}}}
        if disorder:
            settings["fluid"] = {"initial_disorder": disorder}
        return settings, None, dt
    extra = {"solver_settings": {"Configuration": {"cflMethod": 0, "timeStepSize": dt}},
             "disorder": disorder, "disorder_seed": 1}
    return None, extra, dt


def classify(rec: dict) -> dict:
    """The run's class and the figures it was classed by."""
    import numpy as np

    from greenwater.validation import cases as validation_cases

    out = {"class": rec["status"], "front_max_deviation": None, "volume_drift_max": None}
    s = rec.get("series") or {}
    T = np.asarray(s.get("T") or [], float)
    Z = np.asarray(s.get("x_front_over_a") or [], float)
    ok = np.isfinite(T) & np.isfinite(Z)
    if ok.sum() > 1:
        ref = validation_cases.converged_reference("interFoam")
        lo, hi = validation_cases.CONVERGED_RANGE
        sel = (ref["T"] >= lo) & (ref["T"] <= min(hi, T[ok].max())) & np.isfinite(ref["front"])
        if sel.any():
            e = np.interp(ref["T"][sel], T[ok], Z[ok]) - ref["front"][sel]
            out["front_max_deviation"] = float(np.max(np.abs(e)))
    gs = rec.get("greenwater_summary") or {}
    if gs.get("volume_drift_max") is not None:
        out["volume_drift_max"] = float(gs["volume_drift_max"])
    if rec["status"] == "ok":
        if out["volume_drift_max"] is not None and abs(out["volume_drift_max"]) > VOLUME:
            out["class"] = "volume"
        elif out["front_max_deviation"] is None or out["front_max_deviation"] > JET:
            out["class"] = "spurious front"
        else:
            out["class"] = "stable"
    return out


def key(rec: dict) -> tuple:
    return (rec["solver"], rec["resolution"], rec["cfl"], rec["disorder"])


def parse(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--solvers", default=",".join(SOLVERS), help=f"comma-separated, from {','.join(SOLVERS)} [all]")
    ap.add_argument("--cfl", default="0.25,0.5,1,2,4", help="Courant numbers C = dt U / spacing [0.25,0.5,1,2,4]")
    ap.add_argument("--resolutions", default=",".join(RESOLUTIONS), help=f"from {','.join(RESOLUTIONS)} [all]")
    ap.add_argument("--disorder", default="0,0.2", help="initial disorder, spacings [0,0.2]")
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help=f"results folder [{DEFAULT_OUTPUT}]")
    ap.add_argument("--timeout", type=float, default=900.0, help="wall-clock limit of one run, s [900]")
    ap.add_argument("--nice", type=int, default=10, help="niceness of the runs [10]")
    ap.add_argument("--force", action="store_true", help="run again what stability.jsonl already has")
    ap.add_argument("--report-only", action="store_true", help="only rewrite the report from stability.jsonl")
    a = ap.parse_args(argv)
    a.solvers = a.solvers.split(",")
    for s in a.solvers:
        if s not in SOLVERS:
            ap.error(f"--solvers: unknown solver {s!r}; choose from {', '.join(SOLVERS)}")
    a.resolutions = a.resolutions.split(",")
    for r in a.resolutions:
        if r not in RESOLUTIONS:
            ap.error(f"--resolutions: unknown {r!r}; choose from {', '.join(RESOLUTIONS)}")
    try:
        a.cfl = [float(x) for x in a.cfl.split(",")]
        a.disorder = [float(x) for x in a.disorder.split(",")]
    except ValueError as e:
        ap.error(f"--cfl / --disorder: expected comma-separated numbers ({e})")
    if any(c <= 0 for c in a.cfl):
        ap.error("--cfl: every Courant number must be > 0")
    if any(not 0 <= d <= 0.3 for d in a.disorder):
        ap.error("--disorder: every value must lie in [0, 0.3] spacings")
    return a


def main(argv=None) -> int:
    a = parse(argv)
    a.output = a.output.resolve()  # the children run in their own work folders
    a.output.mkdir(parents=True, exist_ok=True)
    path = a.output / "stability.jsonl"
    if not a.report_only:
        done = {key(r) for r in harness.read_jsonl(path)} if not a.force else set()
        installs = {}
        for solver in a.solvers:
            env = harness.SOLVERS[solver]["env"] or solver
            if env not in installs:
                installs[env] = harness.install_solver(solver, print)
        case = harness.dam_break_case()
        # cheapest first: a cut-off map still has every solver's coarse rows
        plan = [(r, c, d, s) for r in a.resolutions for d in a.disorder for c in sorted(a.cfl, reverse=True)
                for s in a.solvers]
        print(f"[plan] {len(plan)} runs into {path}", flush=True)
        for res, cfl, disorder, solver in plan:
            if (solver, res, cfl, disorder) in done:
                continue
            spacing = RESOLUTIONS[res]
            settings, extra, dt = run_spec(solver, cfl, spacing, disorder, case)
            variant = f"C={cfl:g},disorder={disorder:g}"
            inst = installs[harness.SOLVERS[solver]["env"] or solver]
            if not inst["ok"]:
                rec = harness.failed_install_record(solver, "dam_break", res, spacing, inst["error"] or "")
                rec["variant"] = variant
            else:
                rec = harness.execute(solver, "dam_break", res, spacing, a.output, a.timeout, settings, a.nice, print,
                                      spec_extra=extra, variant=variant)
            rec.update(cfl=cfl, disorder=disorder, fixed_dt=dt)
            rec.update(classify(rec))
            rec.pop("series", None) if rec["class"] == "failed_to_install" else None
            with open(path, "a", encoding="utf-8") as f:
                f.write(json.dumps(rec) + "\n")
            m = rec.get("measures") or {}
            print(f"[done] {solver} {res} C={cfl:g} disorder={disorder:g}: {rec['class']}"
                  f" steps={rec.get('steps')} wall_s_per_sim_s={rec.get('wall_s_per_sim_s')}"
                  f" front_rms={m.get('converged_front_rms')} front_max_dev={rec['front_max_deviation']}", flush=True)
    report(a.output)
    return 0


def _fmt(v, f="{:.3f}"):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f.format(v)


def report(out: Path) -> None:
    """stability.md (a table of every run, then one map per solver) and stability.png."""
    recs = {}
    for r in harness.read_jsonl(out / "stability.jsonl"):
        recs[key(r)] = r  # the last record of a map point wins
    if not recs:
        print(f"[report] no runs in {out / 'stability.jsonl'}")
        return
    rs = list(recs.values())
    solvers = [s for s in SOLVERS if any(r["solver"] == s for r in rs)]
    res = [x for x in RESOLUTIONS if any(r["resolution"] == x for r in rs)]
    cfls = sorted({r["cfl"] for r in rs})
    dis = sorted({r["disorder"] for r in rs})
    lines = ["# Stability map: the peers' dam break over time step, resolution and initial disorder", "",
             "Written by `python benchmarks/peers/stability.py` (see its docstring for the classes). Fixed time "
             "step dt = C spacing / U, U = 2 sqrt(2 g a). Each cell: the class, then the front's RMS off the "
             "converged interFoam front (x/a, T = 0.4-2.8) where the run got that far.", ""]
    for s in solvers:
        for d in dis:
            lines += [f"## {harness.SOLVERS[s]['label']}, disorder {d:g} spacings", "",
                      "| resolution | " + " | ".join(f"C = {c:g}" for c in cfls) + " |",
                      "|---|" + "---|" * len(cfls)]
            for x in res:
                cells = []
                for c in cfls:
                    r = recs.get((s, x, c, d))
                    if r is None:
                        cells.append("")
                        continue
                    e = (r.get("measures") or {}).get("converged_front_rms")
                    cells.append(f"{r['class']} {_fmt(e)}")
                lines.append(f"| {x} | " + " | ".join(cells) + " |")
            lines.append("")
    lines += ["## Every run", "",
              "| solver | resolution | C | disorder | dt [s] | class | T reached | steps | wall-s/sim-s | front RMS "
              "| front max dev | volume drift max | first unstable t |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rs, key=lambda r: (SOLVERS.index(r["solver"]), list(RESOLUTIONS).index(r["resolution"]),
                                       r["disorder"], r["cfl"])):
        m = r.get("measures") or {}
        lines.append(f"| {r['solver']} | {r['resolution']} | {r['cfl']:g} | {r['disorder']:g} | {r['fixed_dt']:.3g} | "
                     f"{r['class']} | {_fmt(m.get('T_reached'), '{:.2f}')} | {r.get('steps') or '–'} | "
                     f"{_fmt(r.get('wall_s_per_sim_s'), '{:.1f}')} | {_fmt(m.get('converged_front_rms'))} | "
                     f"{_fmt(r.get('front_max_deviation'))} | {_fmt(r.get('volume_drift_max'), '{:.2%}')} | "
                     f"{_fmt(r.get('first_unstable_time'), '{:.3f}')} |")
    (out / "stability.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    try:
        _chart(out, recs, solvers, res, cfls, dis)
    except Exception as e:  # noqa: BLE001 - the table is written; a plotting failure is reported
        print(f"[report] stability.png not written: {type(e).__name__}: {e}")
    print(f"[report] {out / 'stability.md'}")


def _chart(out, recs, solvers, res, cfls, dis):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    fig, axes = plt.subplots(len(dis), len(solvers), figsize=(2.6 * len(solvers) + 1, 2.2 * len(dis) + 1.2),
                             squeeze=False)
    for j, s in enumerate(solvers):
        for i, d in enumerate(dis):
            ax = axes[i][j]
            for yi, x in enumerate(res):
                for xi, c in enumerate(cfls):
                    r = recs.get((s, x, c, d))
                    if r is None:
                        continue
                    ax.add_patch(plt.Rectangle((xi - 0.5, yi - 0.5), 1, 1, color=COLOURS.get(r["class"], "white")))
                    e = (r.get("measures") or {}).get("converged_front_rms")
                    if e is not None and math.isfinite(e):
                        ax.text(xi, yi, f"{e:.3f}", ha="center", va="center", fontsize=7)
            ax.set_xlim(-0.5, len(cfls) - 0.5)
            ax.set_ylim(-0.5, len(res) - 0.5)
            ax.set_xticks(range(len(cfls)), [f"{c:g}" for c in cfls])
            ax.set_yticks(range(len(res)), res)
            ax.set_title(f"{harness.SOLVERS[s]['label']}\ndisorder {d:g}", fontsize=8)
            if i == len(dis) - 1:
                ax.set_xlabel("C = dt U / spacing")
    used = sorted({r["class"] for r in recs.values()}, key=CLASSES.index)
    fig.legend(handles=[Patch(color=COLOURS[c], label=c) for c in used], loc="lower center", ncol=len(used),
               fontsize=8)
    fig.suptitle("Dam break stability map (cell: front RMS off the converged front, x/a)", fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    fig.savefig(out / "stability.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
