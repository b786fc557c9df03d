"""The ``greenwater`` command line.

    greenwater study laplacians [--output DIR] [--quick]   thesis §5.1.1 convergence study and charts
    greenwater study bvp [--output DIR] [--quick]          thesis §5.1.2 boundary value problems and charts
    greenwater bench operators [--sizes ...]               neighbour search and operator throughput
    greenwater bench poisson [--sizes ...]                 BVP operator products and Krylov time-to-solution
    greenwater info                                        version, backends, threads
"""

from __future__ import annotations

import argparse
import json
import sys


def _study(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="greenwater study", description="Run a verification study.", add_help=False)
    p.add_argument("name", choices=["laplacians", "bvp"], help="which study")
    args, rest = p.parse_known_args(argv)
    if args.name == "laplacians":
        from greenwater.studies import laplacian_convergence

        return laplacian_convergence.main(rest)
    if args.name == "bvp":
        from greenwater.studies import boundary_value_problems

        return boundary_value_problems.main(rest)
    return 2


def _bench(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="greenwater bench", description="Run a benchmark.", add_help=False)
    p.add_argument("name", choices=["operators", "poisson"], help="which benchmark")
    args, rest = p.parse_known_args(argv)
    if args.name == "operators":
        from greenwater.benchmarks import operators

        return operators.main(rest)
    if args.name == "poisson":
        from greenwater.benchmarks import poisson

        return poisson.main(rest)
    return 2


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    commands = {"study": _study, "bench": _bench}
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    if argv[0] == "info":
        import greenwater

        print(json.dumps(greenwater.build_info(), indent=2))
        return 0
    if argv[0] not in commands:
        print(f"greenwater: unknown command {argv[0]!r}; choose one of: {', '.join(commands)}, info", file=sys.stderr)
        return 2
    return commands[argv[0]](argv[1:])


if __name__ == "__main__":
    sys.exit(main())
