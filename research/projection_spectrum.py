"""Spectrum of one step of divergence damping in a walled box (thesis §3.6.3).

One step of the pressure equation (3.65) with divergence damping maps the velocity divergence d
to (I - lambda_F dt K) d, where K = D G L^-1: L the pressure operator with its Neumann wall rows
(3.55)-(3.59), G the renormalised gradient (3.10) the momentum update applies, D the divergence
(3.23) that measures the result. Where K has an eigenvalue below zero, damping amplifies that mode
at a rate proportional to lambda_F. This script builds the three operators on a regular lattice of
m x m points in the unit box (boundary points projected from the first layer, one per wall in the
corners, as the solver does), and prints K's extreme eigenvalues and where the lowest mode lives.

    python research/projection_spectrum.py [m] [--free-surface] [--lambda-l X] [--tangential]

Measured (m = 16): min eigenvalue -0.19 (the four corners), 76 negative eigenvalues
(along the walls), for every Laplacian variant and Neumann form; with L = D G instead, K = I, but
that matrix's condition number is 10^6 (against 6e2 for L) and GMRES does not converge. With no
source in the first layer (--wall-layers 1) the minimum is -0.005 (-0.011 with --jitter 0.15).
With --tangential: a source from the tangential divergence tr((I - n n) grad u) within one
spacing of a wall gives -0.007 as well; in the Lobovsky flow it blew up all the same.
"""
from __future__ import annotations

import argparse

import numpy as np

from greenwater import _core


def assemble(m: int, free_surface: bool, lambda_l: float = 1.0, variant: str = "sum", jitter: float = 0.0) -> dict:
    """The lattice, its boundary points and the three operators: A (the pressure matrix with its
    wall rows), R (values -> right-hand side), G (gradient at the fluid points, 2 rows a point, of
    the pressures at all points), D (divergence at all points of the fluid velocities, the boundary
    points at rest)."""
    d = 1.0 / m
    h = 2.4 * d
    g = (np.arange(m) + 0.5) * d
    X, Y = np.meshgrid(g, g, indexing="ij")
    xf = np.c_[X.ravel(), Y.ravel()]
    xf = xf + jitter * d * np.random.default_rng(0).uniform(-1, 1, xf.shape)
    nf = len(xf)
    walls = [(0, 0.0, (-1.0, 0.0)), (0, 1.0, (1.0, 0.0)), (1, 0.0, (0.0, -1.0))]
    if not free_surface:
        walls.append((1, 1.0, (0.0, 1.0)))
    bp, nrm, par = [], [], []
    for i, x in enumerate(xf):
        for ax, c, n in walls:
            if abs(x[ax] - c) < d:
                b = x.copy()
                b[ax] = c
                bp.append(b), nrm.append(n), par.append(i)
    xs = np.vstack([xf, bp])
    n = len(xs)
    ops = _core.Operators2d(xs, h, "spiked", "openmp")
    kind = np.zeros(n, np.uint8)
    kind[nf:] = 2
    parent = -np.ones(n, np.int32)
    parent[nf:] = par
    if free_surface:  # the top layer is the free surface (Dirichlet), and the walls under it
        kind[:nf][xf[:, 1] > 1 - d] = 1
        for b in range(nf, n):
            if kind[parent[b]] == 1:
                kind[b], parent[b] = 1, -1
    normal = np.zeros((n, 2))
    normal[nf:] = nrm
    eps = 1e-8 if free_surface else 1e-5
    P = _core.PoissonProblem2d(ops, kind, normal, parent, None, None, None, None, variant, "spiked", "spiked",
                               True, eps, "taylor", lambda_l, "stored")
    off, col, val = P.assemble()
    A = np.zeros((n, n))
    for i in range(n):
        A[i, col[off[i]:off[i + 1]]] += val[off[i]:off[i + 1]]
    eye = np.eye(n)
    R = np.column_stack([P.right_hand_side(e) for e in eye])
    G = np.zeros((2 * nf, n))
    for j in range(n):
        gj = ops.gradient(eye[j], "spiked")[:nf]
        G[0::2, j], G[1::2, j] = gj[:, 0], gj[:, 1]
    D = np.zeros((n, 2 * nf))
    for j in range(nf):
        for a in range(2):
            u = np.zeros((n, 2))
            u[j, a] = 1
            D[:, 2 * j + a] = ops.divergence(u, "spiked")
    return dict(A=A, R=R, G=G, D=D, ops=ops, kind=kind, xf=xf, nf=nf, n=n, walls=walls, eye=eye, parent=parent,
                normal=normal)


def build(m: int, free_surface: bool, lambda_l: float, variant: str = "sum", jitter: float = 0.0,
          tangential: bool = False):
    a = assemble(m, free_surface, lambda_l, variant, jitter)
    A, R, G, D, ops, kind, xf, nf, n, walls, eye = (a[k] for k in ("A", "R", "G", "D", "ops", "kind", "xf", "nf", "n",
                                                                   "walls", "eye"))
    d = 1.0 / m
    interior = np.where(kind[:nf] == 0)[0]
    E = np.zeros((n, len(interior)))
    E[interior, np.arange(len(interior))] = 1
    # the tangential divergence tr((I - n n) grad u) per wall within one spacing (--tangential)
    Gs = [np.zeros((nf, nf)), np.zeros((nf, nf))]
    for j in range(nf):
        gj = ops.gradient(eye[j], "spiked")[:nf]
        Gs[0][:, j], Gs[1][:, j] = gj[:, 0], gj[:, 1]
    Dt = D[:nf].copy()
    for i in range(nf):
        for ax, c, nw in walls:
            if abs(xf[i, ax] - c) < d:
                nv = np.asarray(nw)
                for a in range(2):
                    for b in range(2):
                        Dt[i, a::2] -= nv[a] * nv[b] * Gs[b][i]
    # K acts on the source; S G L^-1 with S the source operator: D, or Dt in the wall band
    solve = G @ np.linalg.solve(A, R @ E)
    return (Dt if tangential else D[:nf])[interior] @ solve, xf[interior]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("m", type=int, nargs="?", default=16)
    p.add_argument("--free-surface", action="store_true", help="open top (Dirichlet) instead of a lid")
    p.add_argument("--lambda-l", type=float, default=1.0, help="lambda_L of (3.59)")
    p.add_argument("--variant", default="sum", help="Laplacian variant (naive, sum, basic_inverse, full_inverse, sph)")
    p.add_argument("--wall-layers", type=float, default=0.0,
                   help="no damping source within this many spacings of a wall (the solver's divergence_damping.wall_layers)")
    p.add_argument("--jitter", type=float, default=0.0, help="random displacement of the lattice, units of spacing")
    p.add_argument("--tangential", action="store_true",
                   help="within one spacing of a wall the source is the tangential divergence tr((I - n n) grad u)")
    a = p.parse_args(argv)
    K, x = build(a.m, a.free_surface, a.lambda_l, a.variant, a.jitter, a.tangential)
    if a.wall_layers > 0:  # K acts on the source: columns of masked points vanish
        dist = np.minimum.reduce([x[:, 0], 1 - x[:, 0], x[:, 1]] + ([] if a.free_surface else [1 - x[:, 1]]))
        K = K * (dist >= a.wall_layers / a.m)[None, :]
    w, v = np.linalg.eig(K)
    k = int(np.argmin(w.real))
    where = np.argsort(np.abs(v[:, k]))[::-1][:4]
    print(f"{a.m}x{a.m} points, {'free surface on top' if a.free_surface else 'closed box'}, {a.variant} Laplacian, "
          f"lambda_L = {a.lambda_l}, jitter {a.jitter}, no source within {a.wall_layers} spacings of a wall")
    print(f"eigenvalues of K = D G L^-1: min {w.real.min():.4f}, max {w.real.max():.4f}, "
          f"{int(np.sum(w.real < -1e-9))} negative of {len(w)}")
    print("the lowest mode lives at", np.round(x[where], 3).tolist())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
