"""The measurement behind leaving the wall band without a damping source (research/velocity_map_spectrum.py):
one pressure step as a map of the velocities amplifies wall modes when the band has
the solver's source, and no mode with the adjoint divergence, which is not consistent."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import velocity_map_spectrum as vm  # noqa: E402


def test_a_source_in_the_wall_band_amplifies_wall_modes_and_the_adjoint_is_stable_but_inconsistent():
    p = vm.assemble(10, True)
    ops = vm.source_operators(p)
    for a in (0.15, 1.0):
        solver = vm.largest(vm.velocity_map(p, a, 0, 1, ops["divergence"]))
        band = vm.largest(vm.velocity_map(p, a, 0, 0, ops["divergence"]))
        adjoint = vm.largest(vm.velocity_map(p, a, 0, 0, ops["adjoint"]))
        assert solver < 1.01  # measured 1.0008 / 1.0052: modes under the free surface
        assert band > 1.02 + 0.1 * (a == 1.0)  # measured 1.028 / 1.19
        assert adjoint < 1 + 1e-9  # measured 1.0000
    # a divergence-free field that meets the three walls: u = (sin pi x, -pi y cos pi x)
    x, nf = p["xf"], p["nf"]
    u = np.zeros(2 * nf)
    u[0::2], u[1::2] = np.sin(np.pi * x[:, 0]), -np.pi * x[:, 1] * np.cos(np.pi * x[:, 0])
    in_band = (vm.wall_distance(p) < 0.1) & (p["kind"][:nf] == 0)
    error = {k: np.abs(ops[k] @ u)[in_band].max() for k in ops}
    assert error["fluid-only"] < 0.3  # measured 0.14
    assert error["adjoint"] > 3 * error["divergence"]  # measured 4.9 against 1.0 (the no-slip jump)
