"""The initial fluid: the flood fill's lattice (thesis §4.2.1), then its volume matched to the
region's across the free-surface patches.

The flood fill keeps the lattice nodes whose centres lie on the fluid side of every patch, so
each node stands for one cell of volume Delta^d and the fill's volume is quantised in whole
layers: a free-surface patch at a height that is not a whole number of spacings above the floor
is missed by up to Delta/2 (a tank filled to 0.15 m at Delta = 0.02 m holds 0.14 m of water).

``match_volume`` measures what the quantisation lost or added at the free surface. It can correct
it by whole points (``whole_points=True``), but that partial layer of added (or removed) points at a
flat surface started still water moving at 0.6 m/s, so the set-up only measures it and keeps the
lattice: the fill holds whole layers, up to half a layer off the surface the case asks for
(docs/decisions/022-whole-layers-at-the-free-surface.md). The match by whole points works as follows. A node at distance ``d`` from a free-surface patch has the fraction
``max(0, 1/2 - d/Delta)`` of its cell on the other side: for a kept node that part is fluid the
region does not hold, for a node just beyond the patch (a neighbour of a kept node the fill did
not reach, clear of solid walls) that part is fluid the region holds but the fill left out. Their
difference, in cells, is rounded to a number of points, which are added among the nodes just
beyond the patch (or taken from the kept nodes next to it), spread in proportion to each node's
fraction. The filled volume then matches the region's within half a cell.
"""

from __future__ import annotations

import numpy as np

#: The flood fill keeps nodes at least this far (x Delta) from solid patches (flood_fill.hpp).
FLOOD_FILL_CLEARANCE = 0.5 - 1e-3


def _distance(patches, x):
    """Smallest distance from each point to the patches (inf without patches)."""
    d = np.full(len(x), np.inf)
    for p in patches:
        d = np.minimum(d, np.asarray(p.closest_points(x)[2], float))
    return d


def _spread(weights: np.ndarray, count: int) -> np.ndarray:
    """Indices of ``count`` entries chosen in order, in proportion to ``weights`` (a Bresenham walk)."""
    if count <= 0 or weights.sum() <= 0:
        return np.zeros(0, np.int64)
    acc = np.cumsum(weights) * (count / weights.sum())
    before = np.concatenate([[0.0], acc[:-1]])
    picked = np.flatnonzero(np.floor(acc + 1e-9) > np.floor(before + 1e-9))
    return picked[:count]


def match_volume(points: np.ndarray, patches, spacing: float, lo, dimensions: int, whole_points: bool = False):
    """The region's volume at the free surface, and with ``whole_points`` the flood fill's points
    with that volume matched by whole points (module docstring); without, the points are returned
    as they are (the set-up's default).

    Returns ``(points, region_volume, added)``: the corrected points, the region's volume as
    measured (m^3, or m^2 in 2D) and the number of points added (negative: removed)."""
    d = dimensions
    delta = float(spacing)
    cell = delta ** d
    free = [p for p in patches if p.type == "free_surface"]
    solid = [p for p in patches if p.type == "solid"]
    n = len(points)
    if not free or n == 0:
        return points, n * cell, 0
    dtype = points.dtype
    lo = np.asarray(lo, float)
    k = np.rint((np.asarray(points, float) - lo) / delta - 0.5).astype(np.int64)
    base = k.min(axis=0) - 1
    shape = k.max(axis=0) - base + 2
    key = lambda kk: np.ravel_multi_index(tuple((kk - base).T), tuple(shape))  # noqa: E731
    filled = key(k)
    order = np.argsort(filled)
    filled_sorted = filled[order]

    # kept nodes next to a free-surface patch: the part of their cell beyond it
    x = np.asarray(points, float)
    near = _distance(free, x.astype(dtype))
    over = np.clip(0.5 - near / delta, 0.0, None)

    # nodes just beyond the patch: neighbours the fill did not reach, clear of solid walls
    steps = [s * e for e in np.eye(d, dtype=np.int64) for s in (-1, 1)]
    cand = np.concatenate([k + st for st in steps])
    parent = np.tile(np.arange(n), len(steps))
    ck = key(cand)
    ck, first = np.unique(ck, return_index=True)
    cand, parent = cand[first], parent[first]
    pos = np.searchsorted(filled_sorted, ck)
    reached = (pos < n) & (filled_sorted[np.minimum(pos, n - 1)] == ck)
    cand, parent = cand[~reached], parent[~reached]
    cx = (lo + (cand + 0.5) * delta).astype(dtype)
    cd = _distance(free, cx)
    beyond = np.clip(0.5 - cd / delta, 0.0, None)
    usable = (beyond > 0) & (_distance(solid, cx) >= FLOOD_FILL_CLEARANCE * delta)
    # and on the fluid side of every solid patch: its signed distance keeps the sign it has at
    # the kept neighbour (a flip means the step to the node crosses the wall)
    for p in solid:
        sd_c = np.asarray(p.closest_points(cx)[3], float)
        sd_p = np.asarray(p.closest_points(np.asarray(points)[parent])[3], float)
        usable &= np.sign(sd_c) == np.sign(sd_p)
    cand, cx, beyond = cand[usable], cx[usable], beyond[usable]

    deficit = float(beyond.sum() - over.sum())  # cells the region holds beyond what the fill has
    region_volume = (n + deficit) * cell
    if not whole_points:
        return points, region_volume, 0
    change = int(np.rint(deficit))
    if change > 0:
        picked = _spread(beyond, min(change, len(cx)))
        return np.concatenate([points, cx[picked]]), region_volume, len(picked)
    if change < 0:
        drop = _spread(over, min(-change, n))
        keep = np.ones(n, bool)
        keep[drop] = False
        return points[keep], region_volume, -len(drop)
    return points, region_volume, 0
