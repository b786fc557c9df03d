"""Boundary patches from a validated case (thesis §3.4, §4.2.1, appendix J ``patches``).

Each patch becomes a ``greenwater._core.Patch{2,3}{f,d}``: vertices and primitives (segments in
2D, triangles in 3D) in body coordinates, placed in the world by its rigid transform. Geometry
kinds: ``polyline`` (2D), ``triangle``, ``quad``, ``box`` (2D rectangle or 3D box, outward
normals) and ``mesh`` (STL/OBJ read by trimesh, vertices welded so that closed meshes are closed).
The solver orients every solid patch itself (normals out of the fluid), so the order of the
points does not matter.
"""

from __future__ import annotations

import math

import numpy as np

from greenwater import _core


def _core_class(prefix: str, dimensions: int, dtype) -> type:
    return getattr(_core, f"{prefix}{dimensions}{'f' if np.dtype(dtype) == np.float32 else 'd'}")


def rotation_matrix(dimensions: int, rotate) -> np.ndarray:
    """2D: ``rotate`` in degrees about the origin; 3D: ``{"axis": [...], "angle": degrees}`` (Rodrigues)."""
    if rotate is None:
        return np.eye(dimensions)
    if dimensions == 2:
        a = math.radians(float(rotate))
        return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    k = np.asarray(rotate["axis"], float)
    k = k / np.linalg.norm(k)
    a = math.radians(float(rotate["angle"]))
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(a) * kx + (1 - math.cos(a)) * kx @ kx


def _box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    if len(lo) == 2:
        v = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        return v, np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    v = np.array([[x, y, z] for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])])
    # vertex id = x + 2 y + 4 z; two counter-clockwise triangles per face seen from outside
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = [[a, b, c] for a, b, c, d in quads] + [[a, c, d] for a, b, c, d in quads]
    return v, np.array(tris)


def patch_arrays(spec: dict, dimensions: int):
    """(vertices, primitives) of a validated patch, in body coordinates (before its transform)."""
    g = spec["geometry"]
    if g == "polyline":
        pts = np.asarray(spec["points"], float)
        closed = bool(spec.get("closed", False))
        if closed and len(pts) > 2 and np.allclose(pts[0], pts[-1]):
            pts = pts[:-1]
        n = len(pts)
        seg = [[k, k + 1] for k in range(n - 1)] + ([[n - 1, 0]] if closed else [])
        return pts, np.array(seg)
    if g == "triangle":
        return np.asarray(spec["points"], float), np.array([[0, 1, 2]])
    if g == "quad":
        return np.asarray(spec["points"], float), np.array([[0, 1, 2], [0, 2, 3]])
    if g == "box":
        return _box(spec["min"], spec["max"])
    if g == "mesh":
        import trimesh

        mesh = trimesh.load(spec["file"], force="mesh")
        mesh.merge_vertices()
        mesh.remove_unreferenced_vertices()
        return np.asarray(mesh.vertices, float) * float(spec.get("scale", 1.0)), np.asarray(mesh.faces, np.int64)
    raise ValueError(f"unknown geometry {g!r}")


def build_patch(name: str, spec: dict, dimensions: int, dtype=np.float64):
    """The core patch of one validated case patch, placed by its ``rotate`` and ``translate``."""
    vertices, primitives = patch_arrays(spec, dimensions)
    kind = "solid" if spec["type"] in ("open", "inlet") else spec["type"]  # solid patches with their own condition
    patch = _core_class("Patch", dimensions, dtype)(name, kind, vertices.astype(dtype), primitives)
    rotation = rotation_matrix(dimensions, spec.get("rotate"))
    translation = np.asarray(spec.get("translate") or np.zeros(dimensions), float)
    if spec.get("rotate") is not None or np.any(translation != 0):
        patch.set_transform(rotation.astype(dtype), translation.astype(dtype))
    return patch


def world_bounds(case: dict, types=("solid", "free_surface")):
    """Bounding box of the patches of the given types, in world coordinates."""
    d = case["dimensions"]
    lo, hi = np.full(d, np.inf), np.full(d, -np.inf)
    for spec in case["patches"].values():
        if spec["type"] not in types:
            continue
        v, _ = patch_arrays(spec, d)
        v = v @ rotation_matrix(d, spec.get("rotate")).T + np.asarray(spec.get("translate") or np.zeros(d), float)
        lo, hi = np.minimum(lo, v.min(axis=0)), np.maximum(hi, v.max(axis=0))
    return lo, hi


def flood_fill(patches, spacing: float, lo, hi, flood_points, dimensions: int, dtype=np.float64):
    """The initial fluid points (§4.2.1): the lattice of spacing Delta reachable from the flood points."""
    fill = getattr(_core, f"flood_fill{dimensions}{'f' if np.dtype(dtype) == np.float32 else 'd'}")
    pts, offsets, regions = fill(list(patches), float(spacing), np.asarray(lo, dtype), np.asarray(hi, dtype),
                                 np.asarray(flood_points, dtype).reshape(-1, dimensions))
    return pts, offsets, regions
