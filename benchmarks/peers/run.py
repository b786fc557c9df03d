"""Side-by-side runs of greenwater and its peers (SPlisHSPlasH, PySPH, OpenFOAM) on the same
physical cases; see README.md beside this file.

    python benchmarks/peers/run.py [--quick] [--cases dam_break,lobovsky]
        [--solvers greenwater,dfsph,iisph,pbf,wcsph,pysph_wcsph,pysph_edac,interfoam]
        [--output DIR] [--timeout S] [--force] [--greenwater-settings JSON ...]

Runs one after the other (never in parallel: the timings matter), each in a subprocess of its
own, appends each run's record to DIR/runs.jsonl as it ends (a harness cut off keeps the runs that
finished; a second call skips the records already there unless --force, and retries runs whose
peer failed to install), then writes DIR/report.md with report.py.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402

DEFAULT_OUTPUT = harness.ROOT / "results" / "peers"
QUICK_SOLVERS = ("greenwater", "dfsph")


def parse(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true",
                    help="the dam break at 5 000 particles only, greenwater and DFSPH (unless --solvers/--cases say otherwise)")
    ap.add_argument("--cases", default=None, help="comma-separated: dam_break,lobovsky [both; --quick: dam_break]")
    ap.add_argument("--solvers", default=None, help="comma-separated, from: " + ",".join(harness.ALL_SOLVERS)
                    + " [all; --quick: greenwater,dfsph]")
    ap.add_argument("--resolutions", default=None,
                    help="comma-separated labels to run (dam_break: 5k,20k,80k; lobovsky: 10mm,5mm) [all of the mode's]")
    ap.add_argument("--output", type=Path, default=DEFAULT_OUTPUT, help=f"results folder [{DEFAULT_OUTPUT}]")
    ap.add_argument("--timeout", type=float, default=1200.0, help="wall-clock limit of one run, s [1200 = 20 min]")
    ap.add_argument("--force", action="store_true", help="run again even where runs.jsonl has the record")
    ap.add_argument("--greenwater-settings", action="append", default=None, metavar="JSON",
                    help="a nested dict of case fields merged over greenwater's case, e.g. "
                    "'{\"integration\": {\"velocity\": 1}}'; repeat for several series; '{}' is the default series "
                    "[only the default]")
    ap.add_argument("--nice", type=int, default=10, help="niceness of the runs (other work shares the machine) [10]")
    ap.add_argument("--install-only", action="store_true", help="install the peers and stop")
    ap.add_argument("--no-report", action="store_true", help="do not write report.md at the end")
    a = ap.parse_args(argv)
    a.cases = a.cases.split(",") if a.cases else (["dam_break"] if a.quick else list(harness.CASES))
    a.solvers = a.solvers.split(",") if a.solvers else (list(QUICK_SOLVERS) if a.quick else list(harness.ALL_SOLVERS))
    for c in a.cases:
        if c not in harness.CASES:
            ap.error(f"--cases: unknown case {c!r}; choose from {', '.join(harness.CASES)}")
    for s in a.solvers:
        if s not in harness.SOLVERS:
            ap.error(f"--solvers: unknown solver {s!r}; choose from {', '.join(harness.ALL_SOLVERS)}")
    settings = []
    for text in a.greenwater_settings or ["{}"]:
        try:
            v = json.loads(text)
        except ValueError as e:
            ap.error(f"--greenwater-settings {text!r}: not JSON ({e})")
        if not isinstance(v, dict):
            ap.error(f"--greenwater-settings {text!r}: expected a JSON object of case fields")
        settings.append(v)
    a.greenwater_settings = settings
    a.resolutions = a.resolutions.split(",") if a.resolutions else None
    return a


def log(msg: str) -> None:
    print(msg, flush=True)


def main(argv=None) -> int:
    a = parse(argv)
    a.output = a.output.resolve()  # the children run in their own work folders
    a.output.mkdir(parents=True, exist_ok=True)
    runs_path = a.output / "runs.jsonl"
    done = {harness.run_key(r) for r in harness.read_jsonl(runs_path) if r.get("status") != "failed_to_install"}

    # install each needed peer once, before any timing starts
    installs = {}
    for solver in a.solvers:
        cases = [c for c in a.cases if c in harness.SOLVERS[solver].get("cases", harness.CASES)]
        if not cases:
            continue
        key = harness.SOLVERS[solver]["env"] or solver
        if key not in installs:
            installs[key] = harness.install_solver(solver, log)
            st = installs[key]
            log(f"[install] {key}: " + ("ok" if st["ok"] else "FAILED\n" + (st["error"] or "")))
    if a.install_only:
        return 0 if all(v["ok"] for v in installs.values()) else 1

    plan = []
    for case in a.cases:
        for res_label, spacing in harness.resolutions(case, a.quick):
            if a.resolutions and res_label not in a.resolutions:
                continue
            for solver in a.solvers:
                if case not in harness.SOLVERS[solver].get("cases", harness.CASES):
                    continue
                for settings in (a.greenwater_settings if solver == "greenwater" else [None]):
                    plan.append((solver, case, res_label, spacing, settings))
    log(f"[plan] {len(plan)} runs into {runs_path}")
    t_start = time.perf_counter()
    for solver, case, res_label, spacing, settings in plan:
        variant = harness.variant_label(settings) if solver == "greenwater" else "default"
        key = (solver, variant, case, res_label)
        if key in done and not a.force:
            log(f"[skip] {solver} {case} {res_label} ({variant}): already in runs.jsonl")
            continue
        inst = installs[harness.SOLVERS[solver]["env"] or solver]
        if not inst["ok"]:
            rec = harness.failed_install_record(solver, case, res_label, spacing, inst["error"] or "", settings)
        else:
            rec = harness.execute(solver, case, res_label, spacing, a.output, a.timeout, settings, a.nice, log)
        with open(runs_path, "a", encoding="utf-8") as f:
            f.write(json.dumps(rec) + "\n")
        done.add(key)
        summary = [f"status={rec['status']}"]
        for k in ("particles", "steps", "setup_wall_s", "loop_wall_s", "wall_s_per_sim_s", "point_steps_per_s"):
            v = rec.get(k)
            if v is not None:
                summary.append(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}")
        msr = rec.get("measures") or {}
        for k in ("x_front_final", "height_final", "converged_front_rms", "converged_height_rms", "martin_moyce_rms", "sensor1_peak_Pa", "sensor1_impulse_Pa_s",
                  "sensor2_peak_Pa", "sensor2_inside_band_fraction"):
            if msr.get(k) is not None:
                summary.append(f"{k}={msr[k]:.4g}")
        log("[done] " + " ".join(summary))
        if rec["status"] != "ok" and rec.get("error_tail"):
            log("       " + rec["error_tail"].strip().splitlines()[0][:300])
    log(f"[plan] finished in {time.perf_counter() - t_start:.0f} s")
    if not a.no_report:
        # the report in a process of its own: a plotting failure cannot lose the runs
        r = subprocess.run([sys.executable, str(Path(__file__).resolve().parent / "report.py"), str(a.output)])
        log(f"[report] {a.output / 'report.md'}" + ("" if r.returncode == 0 else f" FAILED (exit {r.returncode})"))
        return 0 if r.returncode == 0 else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
