"""The measurement behind divergence_damping.wall_layers (docs/decisions/007-no-damping-source-in-the-wall-band.md): one step of
divergence damping, (I - lambda_F dt K) with K = D G L^-1, has negative eigenvalues at the walls of
a box; with no damping source in the first layer they almost vanish."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import projection_spectrum as ps  # noqa: E402


def test_damping_is_anti_damped_at_walls_unless_the_first_layer_is_left_out():
    m = 10
    K, x = ps.build(m, False, 1.0)
    lowest = np.linalg.eigvals(K).real.min()
    assert lowest < -0.15  # measured -0.188 (the corners)
    dist = np.minimum.reduce([x[:, 0], 1 - x[:, 0], x[:, 1], 1 - x[:, 1]])
    masked = np.linalg.eigvals(K * (dist >= 1.0 / m)[None, :]).real.min()
    assert masked > -0.01  # measured -0.005
    assert np.linalg.eigvals(K).real.max() < 1.0 + 1e-9  # the bulk is damped, never over-corrected
    # the tangential divergence in the wall band: almost no negative eigenvalue either
    # (measured -0.007), yet in the Lobovsky flow that source blew up (docs/decisions/007-no-damping-source-in-the-wall-band.md)
    Kt, _ = ps.build(m, False, 1.0, tangential=True)
    assert -0.02 < np.linalg.eigvals(Kt).real.min() < 0
