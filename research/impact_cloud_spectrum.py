"""Spectrum of one pressure step on the cloud of the Lobovsky 2D impact: the velocity map of
`velocity_map_spectrum.py`, u -> (I - G L^-1 R S) u, built on the
solver's own cloud at an instant of the impact instead of a lattice, with each point's damping
a_i = min(c_max,i dt / Delta, 1) of (3.70) taken from the snapshot's velocities.

Boundary points are rebuilt as the solver builds them (one projection per wall within one spacing;
left out: the merge of boundary points closer than 0.3 spacing and the gradient guard);
free-surface points are the snapshot's; the Krylov solve is replaced by a sparse LU. The largest
growth factors |1 + mu| come from ARPACK (eigenvalues mu of -G L^-1 R S with the largest real part).

    python research/impact_cloud_spectrum.py [--time 0.4365] [--modes 40]

Measured (5 mm, seed 0, t = 0.4366 s, dt = 0.475 ms; a = 0.16 median at the sensor
corner, 0.53 at most): the solver's step (no source within a spacing of a wall) grows modes at the
sensor corner by 1.023 a step (at x = 1.599, z = 0.018 m: two spacings from the wall, beyond the
band) and 1.013 (x = 1.603, z = 0.035); with the source in the band too, 1.062 at the corner point.
On the regular 12^2 lattice the solver's step grows nothing faster than 1.0008. The modes live in
the tongue running up the wall, between the free surface and the wall band; every Laplacian
variant gives them (naive 1.018, full inverse 1.044, basic inverse 1.054).
"""
from __future__ import annotations

import argparse

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from scipy.spatial import cKDTree

import greenwater as gw
from greenwater import _core
from greenwater.validation import cases

FREE_SURFACE = 5  # simulation.KINDS
LENGTH = 1.61


def snapshot(time: float, spacing: float = 0.005) -> dict:
    case = cases.load("lobovsky_2d")
    case["resolution"]["spacing"] = spacing
    sim = gw.Simulation(case, name="impact_cloud")
    while sim.time < time:
        sim.step()
    s = sim.state()
    nf = s["fluid_size"]
    return {"x": np.ascontiguousarray(s["position"][:nf]), "kind": s["kind"][:nf], "u": s["velocity"][:nf],
            "dt": sim.log["dt"][-1], "t": sim.time, "spacing": spacing}


def growth(snap: dict, band_source: bool, modes: int) -> list:
    xf, d = snap["x"], snap["spacing"]
    nf, h = len(xf), 2.4 * d
    walls = [(0, 0.0, (-1.0, 0.0)), (0, LENGTH, (1.0, 0.0)), (1, 0.0, (0.0, -1.0))]
    bp, nrm, par = [], [], []
    for i, x in enumerate(xf):
        for ax, c, nn in walls:
            if abs(x[ax] - c) < d:
                b = x.copy()
                b[ax] = c
                bp.append(b), nrm.append(nn), par.append(i)
    xs = np.ascontiguousarray(np.vstack([xf, bp]))
    n = len(xs)
    ops = _core.Operators2d(xs, h, "spiked", "openmp")
    kind = np.zeros(n, np.uint8)
    kind[nf:] = 2
    kind[:nf][snap["kind"] == FREE_SURFACE] = 1
    parent = -np.ones(n, np.int32)
    parent[nf:] = par
    for q in range(nf, n):
        if kind[parent[q]] == 1:
            kind[q], parent[q] = 1, -1
    normal = np.zeros((n, 2))
    normal[nf:] = nrm
    P = _core.PoissonProblem2d(ops, kind, normal, parent, None, None, None, None, "sum", "spiked", "spiked", True,
                               1e-8, "taylor", 1.0, "stored")
    off, col, val = P.assemble()
    lu = sla.splu(sp.csr_matrix((val, col, off), shape=(n, n)).tocsc())
    in_band = cKDTree(np.asarray(bp)).query(xf)[0] < d
    pairs = cKDTree(xf).query_ball_point(xf, h)
    u = snap["u"]
    cmax = np.array([np.max(np.linalg.norm(u[js] - u[i], axis=1)) for i, js in enumerate(pairs)])
    a = np.minimum(cmax * snap["dt"] / d, 1.0)  # (3.70) with lambda_C = 1, capped at 1 / dt
    mask = (kind[:nf] == 0) & (np.ones(nf, bool) if band_source else ~in_band)

    def step(v):
        w = np.zeros((n, 2))
        w[:nf] = v.reshape(nf, 2)
        values = np.zeros(n)
        values[:nf][mask] = a[mask] * ops.divergence(w, "spiked")[:nf][mask]
        p = lu.solve(P.right_hand_side(values))
        return (-ops.gradient(p, "spiked")[:nf]).ravel()

    mu, V = sla.eigs(sla.LinearOperator((2 * nf, 2 * nf), matvec=step, dtype=float), k=modes, which="LR",
                     tol=1e-8, maxiter=20000)
    out = []
    for k in np.argsort(-mu.real):
        amp = np.abs(V[0::2, k]) ** 2 + np.abs(V[1::2, k]) ** 2
        out.append((float(abs(1 + mu[k])), xf[int(np.argmax(amp))]))
    return out, a


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--time", type=float, default=0.4365)
    ap.add_argument("--modes", type=int, default=40)
    a = ap.parse_args(argv)
    snap = snapshot(a.time)
    print(f"t = {snap['t']:.4f} s, dt = {1e3 * snap['dt']:.3f} ms, {len(snap['x'])} fluid points")
    for band_source in (False, True):
        modes, damping = growth(snap, band_source, a.modes)
        corner = [(g, x) for g, x in modes if x[0] > LENGTH - 0.06 and x[1] < 0.06]
        label = "source in the wall band too" if band_source else "the solver's step (no source in the wall band)"
        print(f"{label}: largest growth a step " + ", ".join(f"{g:.4f} at ({x[0]:.3f}, {x[1]:.3f})" for g, x in modes[:4]))
        print("  at the sensor corner: " + ", ".join(f"{g:.4f} at ({x[0]:.3f}, {x[1]:.3f})" for g, x in corner[:4]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
