"""What damps the wave tank's waves (cases/wave_tank_2d, docs/decisions/031-density-correction-with-waves.md):
the piston's wave at a coarse spacing over 15 periods under numerical variants, its height from the
probes and from the water's mass (the fluid points in a strip at each probe), the mean levels both
ways, the phase speed against Fenton's, the reflection and the volume. Prints one line per run.

    python research/wave_damping.py [--spacing 0.04] [--until 24] [--file case.json] [--only NAME ...] [--output DIR]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from greenwater.validation import cases

RUNS = {
    "defaults": {},
    "no density correction": {"reordering": {"density_correction": 0}},
    "CFL 0.9": {"integration": {"time_step": {"cfl": 0.9}}},
    "incompressible rows": {"divergence_damping": {"sound_speed": 0}},
    "divergence damping x0.25": {"divergence_damping": {"lambda_c": 0.25, "c_min": 0.05}},
    "divergence damping x2": {"divergence_damping": {"lambda_c": 2.0}},
    "PBD 3 iterations": {"reordering": {"iterations": 3}},
    "PBD 2 iterations": {"reordering": {"iterations": 2}},
    "PBD 1 iteration": {"reordering": {"iterations": 1}},
    "PBD radius 2.0": {"reordering": {"radius": 2.0}},
    "PBD radius 2.0, pairs held 0.7": {"reordering": {"radius": 2.0, "min_pair_distance": 0.7}},
    "PBD radius 2.0, pairs held 0.5": {"reordering": {"radius": 2.0, "min_pair_distance": 0.5}},
    "PBD radius 2.0, pairs held 0.6": {"reordering": {"radius": 2.0, "min_pair_distance": 0.6}},
    "PBD radius 2.0, pairs held 0.8": {"reordering": {"radius": 2.0, "min_pair_distance": 0.8}},
    "PBD pairs held 0.7": {"reordering": {"min_pair_distance": 0.7}},
    "PBD compression 1.005": {"reordering": {"compression": 1.005}},
    "PBD compression 1.01": {"reordering": {"compression": 1.01}},
    "PBD compression 1.02": {"reordering": {"compression": 1.02}},
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--spacing", type=float, default=0.04)
    ap.add_argument("--until", type=float, default=24.0)
    ap.add_argument("--file", default="case.json", help="a case file of cases/wave_tank_2d [case.json: the piston]")
    ap.add_argument("--only", nargs="*", choices=list(RUNS), help="run these variants only")
    ap.add_argument("--output", default="results/wave_damping")
    a = ap.parse_args()
    out = Path(a.output)
    out.mkdir(parents=True, exist_ok=True)
    for i, (name, over) in enumerate(RUNS.items()):
        if a.only and name not in a.only:
            continue
        r = cases.wave_tank(out, spacing=a.spacing, until=a.until, file=a.file, overrides=over, tag_suffix=f"_run{i}")
        print(f"{name}: {r['steps']} steps, {r['wall_s_per_simulated_s']:.2f} wall-s/s; height probes "
              f"{100 * r['height_deviation_mean']:+.1f} %, mass {100 * r['mass_height_deviation_mean']:+.1f} %; mean level "
              f"probes {100 * r['probe_level_mean_m']:+.1f} cm, mass {100 * r['mass_level_mean_m']:+.1f} cm; phase vs Fenton "
              f"{100 * r['phase_speed_error_fenton']:+.1f} %; reflection {r['reflection_coefficient']:.3f}; "
              f"volume {100 * r['volume_drift_max']:.2f} %", flush=True)


if __name__ == "__main__":
    main()
