"""The ``greenwater`` command line.

    greenwater study laplacians [--output DIR] [--quick]   thesis §5.1.1 convergence study and charts
    greenwater study bvp [--output DIR] [--quick]          thesis §5.1.2 boundary value problems and charts
    greenwater bench operators [--sizes ...]               neighbour search and operator throughput
    greenwater bench poisson [--sizes ...]                 BVP operator products and Krylov time-to-solution
    greenwater bench solver [--sizes ...]                  flow-solver point-steps/s and phase breakdown
    greenwater run CASE.json [--output DIR] [--until T]    run a case file (progress bar, results folder)
    greenwater validate CASE|all [--quick] [--output DIR]  flow-solver validation cases and their charts
    greenwater waves reflection PROBES.csv --probes A B C --positions XA XB XC --depth D
                                                           incident and reflected waves (Mansard & Funke)
    greenwater info                                        version, backends, threads
"""

from __future__ import annotations

import argparse
import json
import os
import sys


# command -> (description, {name: module whose main(argv) runs it})
_COMMANDS = {
    "study": ("Run a verification study.", {
        "laplacians": "greenwater.studies.laplacian_convergence",
        "bvp": "greenwater.studies.boundary_value_problems",
    }),
    "bench": ("Run a benchmark.", {
        "operators": "greenwater.benchmarks.operators",
        "poisson": "greenwater.benchmarks.poisson",
        "solver": "greenwater.benchmarks.solver",
    }),
}


def _run(command: str, argv: list[str]) -> int:
    """Dispatches ``greenwater COMMAND NAME [options]`` to NAME's module; options (and --help) go to it."""
    import importlib

    description, modules = _COMMANDS[command]
    p = argparse.ArgumentParser(prog=f"greenwater {command}", description=description, add_help=False)
    p.add_argument("name", choices=sorted(modules), help=f"which {command}")
    args, rest = p.parse_known_args(argv)
    return importlib.import_module(modules[args.name]).main(rest)


def main(argv: list[str] | None = None) -> int:
    """The command line; a failure that is not the user's (a bug) prints one line saying so, and its
    traceback only with GREENWATER_DEBUG=1."""
    import warnings

    def show(message, category, filename, lineno, file=None, line=None):  # one line, no source
        print(f"greenwater: warning: {message}", file=sys.stderr)

    previous, warnings.showwarning = warnings.showwarning, show
    try:
        return _main(argv)
    except KeyboardInterrupt:
        print("greenwater: interrupted", file=sys.stderr)
        return 130
    except FileNotFoundError as e:  # a file the run needs is missing (its message names it and where it looked)
        if os.environ.get("GREENWATER_DEBUG"):
            raise
        print(f"greenwater: error: {e}", file=sys.stderr)
        return 2
    except Exception as e:  # noqa: BLE001 - the last line of defence: one message, never a traceback
        if os.environ.get("GREENWATER_DEBUG"):
            raise
        print(f"greenwater: internal error ({type(e).__name__}: {e}); please report it with the case file "
              "(GREENWATER_DEBUG=1 shows the traceback)", file=sys.stderr)
        return 3
    finally:
        warnings.showwarning = previous


def _main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    if argv[0] == "validate":
        from greenwater.validation.cases import main as validate_main

        return validate_main(argv[1:])
    if argv[0] == "run":
        from greenwater.run_case import main as run_main

        return run_main(argv[1:])
    if argv[0] == "waves":
        from greenwater.wave_analysis import main as waves_main

        return waves_main(argv[1:])
    if argv[0] == "info":
        import greenwater

        print(json.dumps(greenwater.build_info(), indent=2))
        return 0
    if argv[0] not in _COMMANDS:
        print(f"greenwater: unknown command {argv[0]!r}; choose one of: run, validate, {', '.join(_COMMANDS)}, waves, info", file=sys.stderr)
        return 2
    return _run(argv[0], argv[1:])


if __name__ == "__main__":
    sys.exit(main())
