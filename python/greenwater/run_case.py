"""``greenwater run CASE.json [--output DIR] [--until T] [--threads N] [--no-progress]
[--checkpoint-every S] [--restart DIR/checkpoint_NNNNN]``: runs a case file with a progress bar and
writes the results folder (VTU/PVD, probes.csv, log.csv, summary.json, checkpoints). A restart
continues the run of a checkpoint in its results folder (greenwater.checkpoint)."""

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
    p.add_argument("--checkpoint-every", type=float, metavar="S",
                   help="simulated seconds between checkpoints [output.checkpoint_interval of the case]")
    p.add_argument("--restart", metavar="CHECKPOINT",
                   help="continue from this checkpoint (DIR/checkpoint_NNNNN[.npz]), appending to its results folder")
    args = p.parse_args(argv)
    if args.checkpoint_every is not None and not args.checkpoint_every > 0:
        print("greenwater run: --checkpoint-every must be a positive number of seconds", file=sys.stderr)
        return 2

    import greenwater as gw

    if args.threads:
        gw.set_num_threads(args.threads)
    from greenwater.checkpoint import CheckpointError

    try:
        if args.restart:
            sim = gw.Simulation.restart(args.restart, case=args.case)
        else:
            sim = gw.Simulation.from_file(args.case)
    except (gw.CaseError, FileNotFoundError, CheckpointError) as e:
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
    if args.restart:
        folder = os.path.dirname(os.path.abspath(args.restart))
        if args.output and os.path.abspath(args.output) != folder:
            print(f"greenwater run: --output {args.output}: a restart continues in the checkpoint's folder {folder}; "
                  "leave --output out", file=sys.stderr)
            return 2
        out = folder
        print(f"{sim.name}: restarting from {args.restart} at t = {sim.time:.6g} s (step {sim.steps})", file=sys.stderr)
    unit = "m^2" if sim.dimensions == 2 else "m^3"
    print(f"{sim.name}: {sim.initial_points} fluid points, {sim.dimensions}D, spacing {sim.spacing} m, "
          f"fluid volume {sim.fill['volume_filled']:.4g} {unit} (the patches enclose {sim.fill['volume_requested']:.4g}) "
          f"-> {out}", file=sys.stderr)
    try:
        summary = sim.run(until=until, output=out, progress=None if not args.no_progress else False,
                          checkpoint_every=args.checkpoint_every)
    except KeyboardInterrupt as e:
        last = getattr(sim, "last_checkpoint", None)
        print(f"\ngreenwater run: interrupted at t = {sim.time:.4f} s; results so far are in {out}"
              + (f"; continue with --restart {last}" if last else "") + (f" ({e})" if str(e) else ""), file=sys.stderr)
        return 130
    except (RuntimeError, ValueError, MemoryError, OSError) as e:
        last = getattr(sim, "last_checkpoint", None)
        print(f"greenwater run: stopped at t = {sim.time:.4f} s: {_reason(e)}; results so far are in {out}"
              + (f"; the last checkpoint is {last}" if last else ""), file=sys.stderr)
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
