"""``greenwater run CASE.json [--output DIR] [--until T] [--threads N] [--no-progress]``: runs a case file
with a progress bar and writes the results folder (VTU/PVD, probes.csv, log.csv, summary.json)."""

from __future__ import annotations

import argparse
import json
import os
import sys


def _reason(e: BaseException) -> str:
    return f"{e}" if isinstance(e, (ValueError, RuntimeError)) else f"{type(e).__name__}: {e}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="greenwater run", description=__doc__.split("\n")[0])
    p.add_argument("case", help="the JSON case file (thesis appendix J)")
    p.add_argument("--output", help="results folder [output.directory of the case, else ./<name>_results]")
    p.add_argument("--until", type=float, help="simulated time to stop at [end_time of the case]")
    p.add_argument("--threads", type=int, help="OpenMP threads [all cores]")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = p.parse_args(argv)

    import greenwater as gw

    if args.threads:
        gw.set_num_threads(args.threads)
    try:
        sim = gw.Simulation.from_file(args.case)
    except (gw.CaseError, FileNotFoundError) as e:
        print(f"greenwater run: {e}", file=sys.stderr)
        return 2
    except (ValueError, RuntimeError, MemoryError, OSError) as e:  # refused by the core at set-up
        print(f"greenwater run: {args.case}: cannot set up the case: {_reason(e)}", file=sys.stderr)
        return 2
    until = args.until if args.until is not None else sim.case["end_time"]
    if until is None:
        print(f"greenwater run: {args.case}: no end time; set end_time in the case or pass --until", file=sys.stderr)
        return 2
    out = args.output or sim.case["output"]["directory"] or os.path.join(os.getcwd(), f"{sim.name}_results")
    unit = "m^2" if sim.dimensions == 2 else "m^3"
    print(f"{sim.name}: {sim.initial_points} fluid points, {sim.dimensions}D, spacing {sim.spacing} m, "
          f"fluid volume {sim.fill['volume_filled']:.4g} {unit} (the patches enclose {sim.fill['volume_requested']:.4g}) "
          f"-> {out}", file=sys.stderr)
    try:
        summary = sim.run(until=until, output=out, progress=None if not args.no_progress else False)
    except KeyboardInterrupt:
        print(f"\ngreenwater run: interrupted at t = {sim.time:.4f} s; results so far are in {out}", file=sys.stderr)
        return 130
    except (RuntimeError, ValueError, MemoryError, OSError) as e:
        print(f"greenwater run: stopped at t = {sim.time:.4f} s: {_reason(e)}; results so far are in {out}",
              file=sys.stderr)
        return 1
    phases = summary["phase_times"]
    total = sum(phases.values()) or 1.0
    print(f"{sim.name}: t = {summary['time']:.4f} s in {summary['steps']} steps, wall {summary['wall_time']:.1f} s, "
          f"{summary['point_steps_per_second']:.3g} point-steps/s, volume drift {100 * summary['volume_drift']:+.2f} %, "
          f"{summary['points_removed']} points removed")
    print("phases: " + ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in sorted(phases.items(), key=lambda kv: -kv[1])))
    print(json.dumps({"summary": os.path.join(out, "summary.json")}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
