"""Shared fixtures: point clouds on the unit square / cube (thesis §5.1.1 lattices)."""

import numpy as np
import pytest


def lattice(n: int, dim: int, c: float = 0.0, seed: int = 0, dtype=np.float64) -> np.ndarray:
    """n^dim points of spacing 1/n, each shifted by e c dx / 2 with e uniform in [-1, 1]^dim (§5.1.1.2)."""
    dx = 1.0 / n
    axes = [np.arange(n) * dx] * dim
    x = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    if c:
        x = x + np.random.default_rng(seed).uniform(-1.0, 1.0, x.shape) * c * dx / 2
    return np.ascontiguousarray(x, dtype=dtype)


def interior(x: np.ndarray, margin: float, hi: float) -> np.ndarray:
    """Points at least `margin` inside the box [0, hi]^d."""
    return np.all((x >= margin) & (x <= hi - margin), axis=1)


@pytest.fixture(params=[(2, np.float64), (2, np.float32), (3, np.float64), (3, np.float32)], ids=lambda p: f"{p[0]}d-{np.dtype(p[1]).name}")
def config(request):
    return request.param
