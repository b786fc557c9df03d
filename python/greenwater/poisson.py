"""Strong-form boundary value problems on point clouds (thesis §3.6, §5.1.2).

    problem = gw.PoissonProblem(points, radius, boundary=cloud.boundary, laplacian="sum")
    sol = problem.solve(rhs, solver="qmrcgstab", tol=1e-8)
    sol.u, sol.iterations, sol.residual_history

solves  div(beta grad u) - reaction u = f  with, per boundary point, a Dirichlet value, a
Neumann value du/dn (outward normal) or a Robin value of du/dn + alpha u. ``rhs[i]`` is f(x_i)
on interior points and the boundary value on boundary points. The sum Laplacian (the
default, the thesis's choice for the pressure equation) is applied from coefficients kept
aligned with the neighbour lists (or fully matrix-free, ``storage="matrix_free"``); the other
variants are assembled into CSR. ``matrix()`` returns the same operator as ``scipy.sparse``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from greenwater import _core
from greenwater.operators import LAPLACIANS, GreenwaterWarning, Operators, default_kernels

SOLVERS = ("cg", "bicgstab", "gmres", "tfqmr", "qmrcgstab")
NEUMANN_FORMS = ("finite_difference", "taylor", "linear_extrapolation", "second_order")
KINDS = {"interior": 0, "dirichlet": 1, "neumann": 2, "robin": 3}


class SolverError(RuntimeError):
    """A Krylov solve did not converge (iteration limit, breakdown or non-finite values)."""

    def __init__(self, message: str, solution: "PoissonSolution"):
        super().__init__(message)
        self.solution = solution


@dataclass
class Boundary:
    """Boundary conditions of a point cloud, one entry per point.

    kind : (N,) ``"interior" | "dirichlet" | "neumann" | "robin"`` or their codes 0-3
    normal : (N, d) outward unit normals (needed on Neumann and Robin points)
    parent : (N,) the interior point each Neumann / Robin point was projected from (-1 elsewhere)
    alpha : (N,) Robin coefficient alpha of  du/dn + alpha u = g
    """

    kind: np.ndarray
    normal: np.ndarray | None = None
    parent: np.ndarray | None = None
    alpha: np.ndarray | None = None

    def codes(self) -> np.ndarray:
        k = np.asarray(self.kind)
        if k.dtype.kind in "US":
            unknown = set(np.unique(k)) - set(KINDS)
            if unknown:
                raise ValueError(f"boundary.kind: unknown kinds {sorted(unknown)}; use {list(KINDS)}")
            return np.vectorize(KINDS.get, otypes=[np.uint8])(k)
        if k.size and (k.min() < 0 or k.max() > 3):
            raise ValueError("boundary.kind codes must be 0 (interior) .. 3 (robin)")
        return k.astype(np.uint8)


@dataclass
class PoissonSolution:
    u: np.ndarray
    converged: bool
    status: str
    iterations: int
    applications: int
    residual: float
    residual_history: np.ndarray
    error_history: np.ndarray
    seconds: float
    message: str = ""
    solver: str = ""
    extra: dict = field(default_factory=dict)


class PoissonProblem:
    """The linear system of a strong-form BVP on a point cloud (see the module docstring).

    Parameters
    ----------
    points, radius : the cloud and the compact radius h (as for Operators)
    boundary : Boundary (or any object with kind / normal / parent / alpha)
    laplacian : one of ``LAPLACIANS`` (default ``"sum"``, matrix-free)
    kernel, gradient_kernel : weighting functions (default: the thesis's pairing)
    beta, beta_gradient : variable coefficient (N,) and optionally its exact gradient (N, d)
    reaction : (N,) or scalar coefficient of the -reaction u term (implicit time steps)
    neumann : ``"taylor"`` (3.19, default), ``"finite_difference"`` (3.17),
        ``"linear_extrapolation"`` (3.18) or ``"second_order"`` ((3.59) with the tangential
        curvature at the parent from a quadratic fit: exact for quadratic fields)
    lambda_laplacian : lambda_L of (3.19)
    positive_stencil : the §3.6.2 clamp of the sum version (keeps A an M-matrix)
    diagonal_shift : eps_ii of §3.6.2
    storage : sum version only: ``"stored"`` (default; the interior coefficients are evaluated
        once, aligned with the neighbour lists, and each product only reads them) or
        ``"matrix_free"`` (every product re-evaluates them from the cloud, §3.6.1: less memory,
        more arithmetic — the choice for a GPU or for very large clouds)
    """

    def __init__(
        self,
        points,
        radius: float,
        boundary,
        laplacian: str = "sum",
        kernel: str | None = None,
        gradient_kernel: str | None = None,
        beta=None,
        beta_gradient=None,
        reaction=None,
        neumann: str = "taylor",
        lambda_laplacian: float = 1.0,
        positive_stencil: bool = True,
        diagonal_shift: float = 1e-8,
        storage: str = "stored",
        operators: Operators | None = None,
    ):
        if laplacian not in LAPLACIANS:
            raise ValueError(f"unknown laplacian {laplacian!r}; choose one of: {', '.join(LAPLACIANS)}")
        if storage not in ("stored", "matrix_free"):
            raise ValueError(f"storage must be 'stored' or 'matrix_free' (got {storage!r})")
        if neumann not in NEUMANN_FORMS:
            raise ValueError(f"unknown neumann form {neumann!r}; choose one of: {', '.join(NEUMANN_FORMS)}")
        lap_default, grad_default = default_kernels(laplacian)
        self.operators = operators if operators is not None else Operators(points, radius, kernel=grad_default)
        ops = self.operators
        n, d, dt = ops.size, ops.dim, ops.dtype
        bc = boundary if isinstance(boundary, Boundary) else Boundary(
            boundary.kind, getattr(boundary, "normal", None), getattr(boundary, "parent", None), getattr(boundary, "alpha", None)
        )
        kind = bc.codes()
        if kind.shape != (n,):
            raise ValueError(f"boundary.kind must have shape ({n},) (got {kind.shape})")
        needs_parent = np.isin(kind, (2, 3))
        normal = self._array(bc.normal, (n, d), dt, "boundary.normal")
        parent = None if bc.parent is None else np.ascontiguousarray(bc.parent, dtype=np.int32)
        if needs_parent.any():
            if normal is None or parent is None:
                raise ValueError("boundary: Neumann and Robin points need boundary.normal and boundary.parent")
            if parent.shape != (n,):
                raise ValueError(f"boundary.parent must have shape ({n},)")
            bad = needs_parent & ((parent < 0) | (parent >= n))
            if bad.any():
                raise ValueError(f"boundary.parent: {bad.sum()} Neumann/Robin points lack a valid parent (first: point {np.flatnonzero(bad)[0]})")
            if (kind[parent[needs_parent]] != 0).any():
                raise ValueError("boundary.parent must point at interior points")
        alpha = self._array(bc.alpha, (n,), dt, "boundary.alpha")
        if (kind == 3).any() and alpha is None:
            raise ValueError("boundary: Robin points need boundary.alpha")
        beta = self._array(beta, (n,), dt, "beta")
        if beta is not None and not (beta > 0).all():
            raise ValueError("beta must be positive at every point")
        beta_gradient = self._array(beta_gradient, (n, d), dt, "beta_gradient")
        if reaction is not None and np.isscalar(reaction):
            reaction = np.full(n, reaction, dtype=dt)
        reaction = self._array(reaction, (n,), dt, "reaction")
        lap_k = lap_default if kernel is None else kernel
        grad_k = grad_default if gradient_kernel is None else gradient_kernel
        cls = getattr(_core, f"PoissonProblem{d}{'f' if dt == np.float32 else 'd'}")
        self._impl = cls(
            ops._impl, kind, normal, parent, alpha, beta, beta_gradient, reaction, laplacian, lap_k, grad_k,
            bool(positive_stencil), float(diagonal_shift), neumann, float(lambda_laplacian), storage,
        )
        self.laplacian = laplacian
        self.kind = kind
        clumps = self._impl.unconstrained_clumps()
        self.singular = clumps.size > 0
        if self.singular:
            warnings.warn(
                f"the system is singular: {clumps.size} group(s) of points reach no Dirichlet or Robin point "
                f"(first at point {clumps[0]}); the solution is defined up to a constant there (§3.6.2)",
                GreenwaterWarning,
                stacklevel=2,
            )
        if self._impl.degenerate_rows:
            warnings.warn(
                f"{self._impl.degenerate_rows} interior rows had degenerate stencils (corrections dropped or u pinned to 0)",
                GreenwaterWarning,
                stacklevel=2,
            )

    @property
    def size(self) -> int:
        return int(self._impl.size)

    @property
    def matrix_free(self) -> bool:
        return bool(self._impl.matrix_free)

    def apply(self, x) -> np.ndarray:
        """A x."""
        return self._impl.apply(self._vector(x, "x"))

    def rhs_vector(self, rhs) -> np.ndarray:
        """The right-hand side b of A u = b for the problem data ``rhs`` (see the module docstring)."""
        return self._impl.right_hand_side(self._vector(rhs, "rhs"))

    def matrix(self):
        """The operator as a ``scipy.sparse.csr_matrix`` (rows normalised as in the solver)."""
        import scipy.sparse as sp

        offsets, columns, values = self._impl.assemble()
        return sp.csr_matrix((values, columns, offsets), shape=(self.size, self.size))

    def time_apply(self, assembled: bool = False, repeats: int = 5) -> float:
        """Median seconds of one product A x timed in C++: matrix-free (default) or with the CSR
        matrix (assembled once, untimed)."""
        return float(self._impl.time_apply(bool(assembled), int(repeats)))

    def solve(
        self,
        rhs,
        solver: str = "qmrcgstab",
        tol: float = 1e-8,
        max_iterations: int = 1000,
        restart: int = 50,
        x0=None,
        preconditioner: str = "jacobi",
        exact=None,
        matrix_free: bool = True,
        raise_on_failure: bool = True,
    ) -> PoissonSolution:
        """Solves A u = b with a Krylov method (right-preconditioned where the method allows).

        x0 : initial guess (e.g. the previous solution); default zero.
        exact : the exact solution, to record the error per iteration (figure 5.14).
        matrix_free : False solves with the assembled CSR matrix instead (same result).
        raise_on_failure : a non-converged solve raises SolverError (default) or returns
            the solution with ``converged=False``.
        """
        if solver not in SOLVERS:
            raise ValueError(f"unknown solver {solver!r}; choose one of: {', '.join(SOLVERS)}")
        if not (tol > 0):
            raise ValueError("tol must be positive")
        b = self.rhs_vector(rhs)
        x = np.zeros(self.size, dtype=self.operators.dtype) if x0 is None else np.array(self._vector(x0, "x0"), copy=True)
        ex = None if exact is None else self._vector(exact, "exact")
        r = self._impl.solve(b, x, solver, float(tol), int(max_iterations), int(restart), preconditioner, ex, bool(matrix_free))
        sol = PoissonSolution(
            u=x, converged=r["converged"], status=r["status"], iterations=r["iterations"], applications=r["applications"],
            residual=r["residual"], residual_history=r["residual_history"], error_history=r["error_history"],
            seconds=r["seconds"], message=r["message"], solver=solver,
        )
        if not sol.converged and raise_on_failure:
            raise SolverError(
                f"{solver} did not converge: {sol.status} after {sol.iterations} iterations, relative residual "
                f"{sol.residual:.3e} (tol {tol:g}){'; ' + sol.message if sol.message else ''}. Raise max_iterations, "
                "try another solver, or pass raise_on_failure=False to inspect the result",
                sol,
            )
        return sol

    def _vector(self, x, name: str) -> np.ndarray:
        x = np.asarray(x)
        if x.shape != (self.size,):
            raise ValueError(f"{name} must have shape ({self.size},) (got {x.shape})")
        if x.dtype != self.operators.dtype:
            raise TypeError(f"{name} must have dtype {self.operators.dtype} like the points (got {x.dtype})")
        return np.ascontiguousarray(x)

    @staticmethod
    def _array(a, shape, dtype, name):
        if a is None:
            return None
        a = np.asarray(a)
        if a.shape != shape:
            raise ValueError(f"{name} must have shape {shape} (got {a.shape})")
        if not np.isfinite(a).all():
            raise ValueError(f"{name} must be finite")
        return np.ascontiguousarray(a, dtype=dtype)
