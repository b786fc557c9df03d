"""Point clouds for boundary value problems (thesis §5.1.2): fill a region with a scattered
lattice and project the points nearest the boundary onto it as tagged boundary points.

    region = gw.clouds.Polygon(vertices)            # or Box, Ball, LevelSet, ParametricCurve
    cloud = gw.clouds.fill(region, spacing=0.025, scatter=0.6, seed=1, conditions="dirichlet")
    problem = gw.PoissonProblem(cloud.points, 2.7 * cloud.spacing, boundary=cloud.boundary)

Boundary points are generated as in §3.4.2: each is the projection of an interior point
near the boundary (its *parent*, which stays in the cloud and lies along the boundary
normal, as the Neumann rows (3.58) need). Candidates are taken nearest to half a spacing
from the boundary first, and a projection is kept only if no kept boundary point lies
within ``boundary_spacing`` spacings, so the boundary gets one row of roughly equidistant
points. Interior points are scattered by ``scatter`` * spacing / 2 in each coordinate
(§5.1.1.2); boundary points are exact projections.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.spatial import cKDTree

from greenwater.poisson import KINDS, Boundary


# ---- regions ---------------------------------------------------------------------------------------
class Region:
    """A closed region: ``inside(x)``, ``project(x) -> (closest boundary point, outward normal)``, ``bounds``."""

    dim: int
    bounds: tuple[np.ndarray, np.ndarray]

    def inside(self, x: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def project(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - interface
        raise NotImplementedError


class Polygon(Region):
    """A simple closed polygon in 2D, vertices (M, 2) in either orientation."""

    def __init__(self, vertices):
        v = np.asarray(vertices, dtype=float)
        if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
            raise ValueError("Polygon: vertices must have shape (M, 2) with M >= 3")
        if np.allclose(v[0], v[-1]):
            v = v[:-1]
        area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
        if area == 0:
            raise ValueError("Polygon: vertices enclose no area")
        self._v = v if area > 0 else v[::-1]  # counter-clockwise: outward normal = edge direction turned right
        self.dim = 2
        self.bounds = (self._v.min(axis=0), self._v.max(axis=0))

    def inside(self, x):
        x = np.asarray(x, dtype=float)
        a, b = self._v, np.roll(self._v, -1, axis=0)
        inside = np.zeros(len(x), dtype=bool)
        for p, q in zip(a, b):  # crossing number
            crosses = (p[1] > x[:, 1]) != (q[1] > x[:, 1])
            with np.errstate(divide="ignore", invalid="ignore"):
                xc = p[0] + (x[:, 1] - p[1]) * (q[0] - p[0]) / (q[1] - p[1])
            inside ^= crosses & (x[:, 0] < xc)
        return inside

    def project(self, x):
        x = np.asarray(x, dtype=float)
        a, b = self._v, np.roll(self._v, -1, axis=0)
        best_d = np.full(len(x), np.inf)
        best_p = np.zeros_like(x)
        best_n = np.zeros_like(x)
        for p, q in zip(a, b):
            e = q - p
            t = np.clip(((x - p) @ e) / (e @ e), 0.0, 1.0)
            c = p + t[:, None] * e
            d = np.linalg.norm(x - c, axis=1)
            closer = d < best_d
            best_d[closer], best_p[closer] = d[closer], c[closer]
            best_n[closer] = np.array([e[1], -e[0]]) / np.linalg.norm(e)
        return best_p, best_n


class ParametricCurve(Polygon):
    """A closed curve (x(theta), y(theta)), theta in [0, 2 pi), as a fine polygon."""

    def __init__(self, curve: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]], samples: int = 4096):
        theta = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
        xs, ys = curve(theta)
        super().__init__(np.stack([xs, ys], axis=1))


class Box(Region):
    """The axis-aligned box [lo, hi] in 2D or 3D."""

    def __init__(self, lo, hi):
        self.lo, self.hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        if self.lo.shape != self.hi.shape or self.lo.size not in (2, 3) or not (self.hi > self.lo).all():
            raise ValueError("Box: lo and hi must be 2- or 3-vectors with hi > lo")
        self.dim = self.lo.size
        self.bounds = (self.lo, self.hi)

    def inside(self, x):
        return np.all((x > self.lo) & (x < self.hi), axis=1)

    def project(self, x):
        x = np.asarray(x, dtype=float)
        gaps = np.concatenate([x - self.lo, self.hi - x], axis=1)  # distance to each face
        face = np.argmin(gaps, axis=1)
        p = x.copy()
        n = np.zeros_like(x)
        rows = np.arange(len(x))
        axis = face % self.dim
        low = face < self.dim
        p[rows, axis] = np.where(low, self.lo[axis], self.hi[axis])
        n[rows, axis] = np.where(low, -1.0, 1.0)
        return p, n


class LevelSet(Region):
    """The region phi(x) < 0 for a smooth phi, inside the box ``bounds``; projection by Newton
    steps x <- x - phi grad(phi) / |grad(phi)|^2 (central-difference gradient)."""

    def __init__(self, phi: Callable[[np.ndarray], np.ndarray], bounds, iterations: int = 30):
        lo, hi = (np.asarray(b, dtype=float) for b in bounds)
        self.phi, self.dim, self.bounds, self.iterations = phi, lo.size, (lo, hi), iterations
        self._eps = 1e-7 * float(np.max(hi - lo))

    def gradient(self, x):
        g = np.empty_like(x)
        for k in range(self.dim):
            e = np.zeros(self.dim)
            e[k] = self._eps
            g[:, k] = (self.phi(x + e) - self.phi(x - e)) / (2 * self._eps)
        return g

    def inside(self, x):
        return self.phi(np.asarray(x, dtype=float)) < 0

    def project(self, x):
        y = np.array(x, dtype=float)
        for _ in range(self.iterations):
            g = self.gradient(y)
            step = (self.phi(y) / np.maximum(np.sum(g * g, axis=1), 1e-300))[:, None] * g
            y -= step
            if np.abs(step).max(initial=0.0) < 1e-13:
                break
        g = self.gradient(y)
        return y, g / np.linalg.norm(g, axis=1, keepdims=True)


class Ball(LevelSet):
    """The ball |x - centre| < radius (2D disc or 3D sphere), with exact projection."""

    def __init__(self, centre, radius: float):
        c = np.asarray(centre, dtype=float)
        super().__init__(lambda x: np.linalg.norm(x - c, axis=1) - radius, (c - radius, c + radius))
        self.centre, self.radius = c, float(radius)

    def project(self, x):
        d = np.asarray(x, dtype=float) - self.centre
        n = d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
        return self.centre + self.radius * n, n


# ---- filling -----------------------------------------------------------------------------------------
@dataclass
class BoundaryCloud:
    """A filled region: points (N, d) and per-point kind, normal, parent (see Boundary)."""

    points: np.ndarray
    kind: np.ndarray
    normal: np.ndarray
    parent: np.ndarray
    spacing: float

    @property
    def boundary(self) -> Boundary:
        return Boundary(self.kind, self.normal, self.parent)

    @property
    def interior(self) -> np.ndarray:
        return self.kind == KINDS["interior"]


def fill(
    region: Region,
    spacing: float,
    scatter: float = 0.0,
    seed: int = 0,
    conditions: str | Callable[[np.ndarray, np.ndarray], np.ndarray] = "dirichlet",
    layer: float = 1.0,
    boundary_spacing: float = 0.5,
    dtype=np.float64,
) -> BoundaryCloud:
    """Fills ``region`` with a lattice of ``spacing``, scattered by ``scatter`` (c of §5.1.1.2),
    and adds boundary points projected from the interior points within ``layer`` spacings of
    the boundary. ``conditions`` is a kind for every boundary point (``"dirichlet"``,
    ``"neumann"``, ``"robin"``) or a function (points, normals) -> kinds."""
    if not (spacing > 0):
        raise ValueError("fill: spacing must be positive")
    if not (0 <= scatter < 2):
        raise ValueError("fill: scatter must lie in [0, 2)")
    lo, hi = region.bounds
    axes = [np.arange(lo[k] + 0.5 * spacing, hi[k], spacing) for k in range(region.dim)]
    x = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, region.dim)
    rng = np.random.default_rng(seed)
    x = x + rng.uniform(-1.0, 1.0, x.shape) * scatter * spacing / 2
    x = x[region.inside(x)]
    foot, normal = region.project(x)
    dist = np.linalg.norm(x - foot, axis=1)
    candidates = np.flatnonzero(dist < layer * spacing)
    order = candidates[np.argsort(np.abs(dist[candidates] - 0.5 * spacing), kind="stable")]
    kept: list[int] = []
    min_gap = boundary_spacing * spacing
    cell: dict[tuple, list[int]] = {}
    for i in order:  # greedy, one row of roughly equidistant boundary points
        key = tuple(np.floor(foot[i] / min_gap).astype(int))
        near = [j for off in np.ndindex(*(3,) * region.dim) for j in cell.get(tuple(np.add(key, off) - 1), ())]
        if near and np.min(np.linalg.norm(foot[near] - foot[i], axis=1)) < min_gap:
            continue
        cell.setdefault(key, []).append(i)
        kept.append(i)
    kept = np.array(sorted(kept), dtype=np.int64)
    n_int = len(x)
    points = np.concatenate([x, foot[kept]])
    kind = np.zeros(len(points), dtype=np.uint8)
    normals = np.zeros_like(points)
    parent = np.full(len(points), -1, dtype=np.int32)
    normals[n_int:] = normal[kept]
    parent[n_int:] = kept
    if isinstance(conditions, str):
        labels = np.full(len(kept), conditions)
    else:
        labels = np.asarray(conditions(foot[kept], normal[kept]))
        if labels.shape != (len(kept),):
            raise ValueError("fill: conditions(points, normals) must return one kind per boundary point")
    kind[n_int:] = Boundary(labels).codes()
    if (kind[n_int:] == 0).any():
        raise ValueError("fill: every boundary point needs a condition other than 'interior'")
    return BoundaryCloud(points.astype(dtype), kind, normals.astype(dtype), parent, float(spacing))


def unit_box(dim: int) -> Box:
    return Box(np.zeros(dim), np.ones(dim))


def star(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The star of §5.1.2.2: r = 0.5 + 0.2 sin(5 theta)."""
    r = 0.5 + 0.2 * np.sin(5 * theta)
    return np.cos(theta) * r, np.sin(theta) * r


def flower_phi(x: np.ndarray) -> np.ndarray:
    """The flower of §5.1.2.3: phi = 0.4 cos(8 theta) + sqrt(x^2 + y^2) - pi."""
    theta = np.arctan2(x[:, 1], x[:, 0])
    return 0.4 * np.cos(8 * theta) + np.hypot(x[:, 0], x[:, 1]) - np.pi
