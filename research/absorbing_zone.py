"""The absorbing relaxation zone of the numerical wave tank (cases/wave_tank_2d) in its variants:
(3.101) once per step against a sponge of a given damping rate, weighting shapes and zone lengths.
Prints the reflection coefficient (Mansard & Funke, the case's probe triple, the last six periods)
and the incident height for each (docs/decisions/024-absorbing-zones.md).

    python research/absorbing_zone.py [--spacing 0.04] [--until 24]
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

import greenwater as gw
from greenwater.wave_analysis import reflection

CASE = Path(__file__).resolve().parents[1] / "cases" / "wave_tank_2d" / "case.json"

VARIANTS = {
    "per-step exponential 3.5": {"weighting": "exponential", "beta": 3.5},
    "sponge 2w exponential 3.5": {"weighting": "exponential", "beta": 3.5, "rate": "2w"},
    "sponge 2w spiky 2": {"weighting": "spiky", "beta": 2.0, "rate": "2w"},
    "sponge 4w spiky 2": {"weighting": "spiky", "beta": 2.0, "rate": "4w"},
    "sponge 1w spiky 2": {"weighting": "spiky", "beta": 2.0, "rate": "1w"},
    "sponge 1w spiky 2 + source": {"weighting": "spiky", "beta": 2.0, "rate": "1w", "source": True},
    "per-step exponential 3.5 + source": {"weighting": "exponential", "beta": 3.5, "source": True},
    "sponge 0.5w spiky 2 + source": {"weighting": "spiky", "beta": 2.0, "rate": "0.5w", "source": True},
    "sponge 1w spiky 2, 2.5 wavelengths": {"weighting": "spiky", "beta": 2.0, "rate": "1w", "length": 9.3},
}


def run(variant: dict, spacing: float, until: float):
    c = json.loads(CASE.read_text())
    c["resolution"]["spacing"] = spacing
    c["end_time"] = until
    wm = c["patches"]["piston"]["wavemaker"]
    w = 2 * math.pi / wm["period"]
    zone = c["relaxation_zones"]["absorber"]
    variant = dict(variant)
    length = variant.pop("length", None)
    if length:  # the zone starts where it did and the tank grows behind it
        end = zone["min"][0] + length
        zone["max"][0] = end
        c["patches"]["tank"]["points"][1][0] = c["patches"]["tank"]["points"][2][0] = end
        c["patches"]["water"]["points"][1][0] = end + 0.5
    for k, v in variant.items():
        zone[k] = float(v[:-1]) * w if k == "rate" else v
    sim = gw.Simulation(c, base_dir=str(CASE.parent))
    t0 = time.perf_counter()
    sim.run(progress=False)
    p = sim.probes
    t = np.asarray(p["time"])
    names = sim.wave_probe_names[-3:]
    xs = [q[0] for q in c["wave_probes"][-3:]]
    T = wm["period"]
    still = c["patches"]["water"]["points"][0][1]
    r = reflection(t, [np.asarray(p[n]) - still for n in names], xs, wm["depth"], start=until - 6 * T, end=until,
                   period=T)
    return r["reflection_coefficient"], r["incident_height"], time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spacing", type=float, default=0.04)
    ap.add_argument("--until", type=float, default=24.0)
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS))
    a = ap.parse_args()
    for name in a.variants:
        k, h, wall = run(VARIANTS[name], a.spacing, a.until)
        print(f"{name}: reflection {k:.3f}, incident height {h:.4f} m, wall {wall:.0f} s", flush=True)


if __name__ == "__main__":
    main()
