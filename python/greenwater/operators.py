"""Meshless weighted-least-squares operators on a point cloud (thesis §3.1-3.3).

``Operators(points, radius)`` finds every point's neighbours within the compact radius
``radius`` (the thesis's h: every weighting function vanishes for r >= h) and evaluates the
renormalised gradient (3.10), divergence (3.23), curl (3.25), Shepard interpolation (3.4),
the Laplacians of §3.3.2 and the SPH baseline, and the neighbourhood volume (3.46).

Arrays: ``points`` is ``(N, 2)`` or ``(N, 3)``, float32 or float64; fields have the same
dtype. The points are copied once (the operators own their cloud); fields are read in
place when they are C-contiguous (otherwise copied once) and results are new arrays, except
``neighbours()``, which returns read-only views of the C++ lists.
"""

from __future__ import annotations

import numbers
import warnings

import numpy as np

from greenwater import _core

WEIGHTINGS: tuple[str, ...] = tuple(_core.weighting_names())
"""Names of the weighting functions: table C.1 (1-8), ``"blunt"`` (5.5), ``"spiked"`` (5.6)."""

LAPLACIANS: tuple[str, ...] = tuple(_core.laplacian_names())
"""``"naive"`` (3.30), ``"sum"`` (3.36), ``"basic_inverse"`` (3.44), ``"full_inverse"`` (3.40), ``"sph"`` (Brookshaw)."""

_ISOLATED, _ILL_CONDITIONED, _DEGENERATE = 1, 2, 4


class GreenwaterWarning(UserWarning):
    """A result is defined but degraded (e.g. points with too few neighbours)."""


def weight(kernel: str, q) -> np.ndarray:
    """W(q) of a weighting function, q = r / h (W = 0 for q >= 1), with W(0) = 1 as in table C.1."""
    _check_name(kernel, WEIGHTINGS, "kernel")
    q = np.asarray(q, dtype=float)
    return np.vectorize(lambda v: _core.weight(kernel, float(v)), otypes=[float])(q)


def default_kernels(variant: str) -> tuple[str, str]:
    """The (Laplacian, gradient) weighting functions the thesis pairs with a Laplacian (§5.1.1.2)."""
    _check_name(variant, LAPLACIANS, "variant")
    lap, grad = _core.default_weighting(variant)
    return lap, grad


def morton_order(points, cell_size: float) -> np.ndarray:
    """Permutation that sorts points along a Morton (Z-order) curve through cells of ``cell_size``.

    ``points[order]`` is the reordered cloud; neighbour loops on it read memory in order.
    """
    pts = _check_points(points)
    cell_size = _check_positive(cell_size, "cell_size")
    return getattr(_core, f"morton_order{_suffix(pts)}")(pts, cell_size)


class Operators:
    """WLS operators on a fixed point cloud.

    Parameters
    ----------
    points : (N, 2) or (N, 3) float32 or float64 array
    radius : compact radius h (> 0); neighbours are the points closer than h
    kernel : default weighting function for the gradient, divergence, curl, interpolation,
        renormalisation and neighbourhood volume (one of ``WEIGHTINGS``)
    backend : ``"openmp"`` (default) or ``"cuda"`` (see ``greenwater.backends()``)
    """

    def __init__(self, points, radius: float, kernel: str = "wendland_c2", backend: str = "openmp"):
        pts = _check_points(points)
        radius = _check_positive(radius, "radius")
        _check_name(kernel, WEIGHTINGS, "kernel")
        if backend not in ("openmp", "cuda"):
            raise ValueError(f"backend must be 'openmp' or 'cuda' (got {backend!r})")
        self._dim = pts.shape[1]
        self._dtype = pts.dtype
        self._kernel = kernel
        self._quality: dict[str, np.ndarray] = {}
        cls = getattr(_core, f"Operators{_suffix(pts)}")
        self._impl = cls(pts, radius, kernel, backend)

    # ---- properties -------------------------------------------------------------------------
    @property
    def size(self) -> int:
        """Number of points N."""
        return int(self._impl.size)

    @property
    def dim(self) -> int:
        return self._dim

    @property
    def dtype(self) -> np.dtype:
        return self._dtype

    @property
    def radius(self) -> float:
        return float(self._impl.radius)

    @property
    def kernel(self) -> str:
        return self._kernel

    @property
    def backend(self) -> str:
        return str(self._impl.backend)

    def __repr__(self) -> str:
        return (
            f"Operators(N={self.size}, dim={self.dim}, dtype={self.dtype}, radius={self.radius:g}, "
            f"kernel={self.kernel!r}, backend={self.backend!r})"
        )

    # ---- neighbourhoods and stencils ------------------------------------------------------------
    def neighbours(self) -> tuple[np.ndarray, np.ndarray]:
        """CSR neighbour lists ``(offsets, indices)``: the neighbours of i are ``indices[offsets[i]:offsets[i+1]]``.

        Views of the C++ arrays (no copy), kept valid by this object; self is excluded.
        """
        offsets, indices = self._impl.neighbours()
        offsets.flags.writeable = False
        indices.flags.writeable = False
        return offsets, indices

    def renormalisation(self, kernel: str | None = None) -> np.ndarray:
        """Renormalisation tensors B_i (3.9), shape (N, d, d)."""
        return self._stencil(kernel)[0]

    def offset(self, kernel: str | None = None) -> np.ndarray:
        """Offset vectors o_i (3.12), shape (N, d)."""
        return self._stencil(kernel)[1]

    def renormalised_offset(self, kernel: str | None = None) -> np.ndarray:
        """B_i o_i, shape (N, d): the correction of the sum Laplacian (3.36) and of (3.46)."""
        return self._stencil(kernel)[2]

    def neighbourhood_volume(self, kernel: str | None = None) -> np.ndarray:
        """Non-dimensional neighbourhood volume (3.46), shape (N,); small at the edge of the cloud (3.47)."""
        k = self._kernel_name(kernel)
        self._warn_quality(k, "neighbourhood_volume")
        return self._impl.neighbourhood_volume(k)

    def ill_conditioned(self, kernel: str | None = None) -> np.ndarray:
        """Boolean mask of points whose B_i could not be inverted reliably (too few, collinear or
        coplanar neighbours, or none): their operators use a regularised inverse (or are zero)."""
        return self._quality_of(self._kernel_name(kernel)) != 0

    # ---- first derivatives and interpolation ------------------------------------------------------
    def gradient(self, f, kernel: str | None = None) -> np.ndarray:
        """Renormalised gradient (3.10): (N,) -> (N, d); a field (N, k) -> (N, k, d), [i, a, b] = d f_a / d x_b."""
        k = self._kernel_name(kernel)
        f = self._field(f, "f")
        self._warn_quality(k, "gradient")
        if f.ndim == 1:
            return self._impl.gradient(f, k)
        if f.shape[1] == self._dim:
            return self._impl.jacobian(np.ascontiguousarray(f), k)
        return np.stack([self._impl.gradient(f[:, a], k) for a in range(f.shape[1])], axis=1)

    def divergence(self, u, kernel: str | None = None) -> np.ndarray:
        """Divergence (3.23) of a vector field (N, d) -> (N,)."""
        k = self._kernel_name(kernel)
        u = self._vector_field(u)
        self._warn_quality(k, "divergence")
        return self._impl.divergence(u, k)

    def curl(self, u, kernel: str | None = None) -> np.ndarray:
        """Curl (3.25) of a vector field (N, d): (N,) out-of-plane component in 2D, (N, 3) in 3D."""
        k = self._kernel_name(kernel)
        u = self._vector_field(u)
        self._warn_quality(k, "curl")
        return self._impl.curl(u, k)

    def interpolate(self, f, at, kernel: str | None = None) -> np.ndarray:
        """Shepard interpolation (3.4) of f (N,) or (N, k) at locations ``at`` (M, d).

        Locations with no point within the radius get NaN (with a GreenwaterWarning).
        """
        k = self._kernel_name(kernel)
        f = self._field(f, "f")
        at = np.asarray(at)
        if at.ndim != 2 or at.shape[1] != self._dim:
            raise ValueError(f"at must have shape (M, {self._dim}) (got {at.shape})")
        if at.dtype != self._dtype:
            raise TypeError(f"at must have dtype {self._dtype} like the points (got {at.dtype}); use .astype(np.{self._dtype})")
        at = np.ascontiguousarray(at)
        m = at.shape[0]
        out = np.empty((m,) + f.shape[1:], dtype=self._dtype)
        quality = np.zeros(m, dtype=np.uint8)
        for comp in _components(f):
            self._impl.interpolate(f[comp], at, k, out[comp], quality)
        empty = int(np.count_nonzero(quality))
        if empty:
            warnings.warn(
                f"interpolate: {empty} of {m} locations have no point within the radius {self.radius:g}; "
                "their values are NaN",
                GreenwaterWarning,
                stacklevel=2,
            )
        return out

    # ---- Laplacians ---------------------------------------------------------------------------
    def laplacian(self, f, variant: str = "sum", kernel: str | None = None, gradient_kernel: str | None = None):
        """Meshless Laplacian of f (N,) or (N, k) (per component).

        variant : ``"sum"`` (3.36), ``"naive"`` (3.30), ``"basic_inverse"`` (3.44),
            ``"full_inverse"`` (3.40) or ``"sph"`` (Brookshaw's SPH form, the baseline).
        kernel, gradient_kernel : weighting functions of the Laplacian's sums and of the
            gradient it needs; by default those the thesis pairs with the variant
            (``default_kernels(variant)``).
        """
        lap_k, grad_k = self._laplacian_kernels(variant, kernel, gradient_kernel)
        f = self._field(f, "f")
        out = np.empty_like(f)
        quality = np.zeros(self.size, dtype=np.uint8)
        for comp in _components(f):
            self._impl.laplacian(f[comp], variant, lap_k, grad_k, out[comp], quality)
        if quality.any():
            warnings.warn(
                f"laplacian({variant!r}): {_describe(quality, self.size)}", GreenwaterWarning, stacklevel=2
            )
        return out

    def time_laplacian(
        self, f, variant: str = "sum", kernel: str | None = None, gradient_kernel: str | None = None, repeats: int = 5
    ) -> float:
        """Median wall time (s) of one Laplacian evaluation from scratch, timed in C++: the
        stencils and the gradient it needs included, the neighbour search excluded (table 5.1)."""
        lap_k, grad_k = self._laplacian_kernels(variant, kernel, gradient_kernel)
        f = self._field(f, "f")
        if f.ndim != 1:
            raise ValueError("time_laplacian takes a scalar field (N,)")
        return float(self._impl.time_laplacian(np.ascontiguousarray(f), variant, lap_k, grad_k, int(repeats)))

    # ---- helpers --------------------------------------------------------------------------------
    def _kernel_name(self, kernel: str | None) -> str:
        if kernel is None:
            return self._kernel
        _check_name(kernel, WEIGHTINGS, "kernel")
        return kernel

    def _laplacian_kernels(self, variant, kernel, gradient_kernel) -> tuple[str, str]:
        lap_default, grad_default = default_kernels(variant)
        lap_k = lap_default if kernel is None else self._kernel_name(kernel)
        grad_k = grad_default if gradient_kernel is None else self._kernel_name(gradient_kernel)
        return lap_k, grad_k

    def _stencil(self, kernel):
        k = self._kernel_name(kernel)
        b, o, bo, _, quality = self._impl.renormalisation(k)
        self._quality[k] = quality
        return b, o, bo

    def _quality_of(self, k: str) -> np.ndarray:
        if k not in self._quality:
            self._stencil(k)
        return self._quality[k]

    def _warn_quality(self, k: str, what: str) -> None:
        q = self._quality_of(k)
        if q.any():
            warnings.warn(
                f"{what} (kernel {k!r}): {_describe(q, self.size)}; see Operators.ill_conditioned()",
                GreenwaterWarning,
                stacklevel=3,
            )

    def _field(self, f, name: str) -> np.ndarray:
        f = np.asarray(f)
        if f.dtype != self._dtype:
            raise TypeError(
                f"{name} must have dtype {self._dtype} like the points (got {f.dtype}); "
                f"convert it with .astype(np.{self._dtype})"
            )
        if f.ndim not in (1, 2) or f.shape[0] != self.size:
            raise ValueError(f"{name} must have shape ({self.size},) or ({self.size}, k) (got {f.shape})")
        return f

    def _vector_field(self, u) -> np.ndarray:
        u = self._field(u, "u")
        if u.ndim != 2 or u.shape[1] != self._dim:
            raise ValueError(f"u must have shape ({self.size}, {self._dim}) (got {u.shape})")
        return np.ascontiguousarray(u)


def _describe(quality: np.ndarray, n: int) -> str:
    """Counts of each stencil flag, as a sentence."""
    parts = []
    for flag, text in (
        (_ISOLATED, "without neighbours (value 0)"),
        (_ILL_CONDITIONED, "ill-conditioned (regularised inverse)"),
        (_DEGENERATE, "with a non-positive normalising sum (value 0)"),
    ):
        k = int(np.count_nonzero(quality & flag))
        if k:
            parts.append(f"{k} {text}")
    return f"of {n} points, " + ", ".join(parts)


def _components(f: np.ndarray):
    """Index expressions selecting each scalar component of f (N,) or (N, k), as views."""
    if f.ndim == 1:
        return [np.s_[:]]
    return [np.s_[:, a] for a in range(f.shape[1])]


def _suffix(pts: np.ndarray) -> str:
    """Suffix of the compiled class for this dimension and precision: "2f", "2d", "3f", "3d"."""
    return f"{pts.shape[1]}{'f' if pts.dtype == np.float32 else 'd'}"


def _check_points(points) -> np.ndarray:
    pts = np.asarray(points)
    if pts.dtype not in (np.float32, np.float64):
        raise TypeError(f"points must be float32 or float64 (got {pts.dtype}); use .astype(np.float64)")
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise ValueError(f"points must have shape (N, 2) or (N, 3) (got {pts.shape})")
    finite = np.isfinite(pts).all(axis=1)
    if not finite.all():
        bad = np.flatnonzero(~finite)
        raise ValueError(f"points must be finite: {bad.size} rows contain NaN or inf (first: row {bad[0]})")
    return np.ascontiguousarray(pts)


def _check_positive(value, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number (got {type(value).__name__})")
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be positive and finite (got {value})")
    return v


def _check_name(value, valid, what: str) -> None:
    if value not in valid:
        raise ValueError(f"unknown {what} {value!r}; choose one of: {', '.join(valid)}")
