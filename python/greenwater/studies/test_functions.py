"""Analytic test functions with exact Laplacians for the operator studies (thesis §5.1.1).

Franke's bivariate function (5.1) and its trivariate extension are sums of separable
exponentials, ``f = sum_t a_t exp(sum_k phi_tk(x_k))`` with each exponent ``phi_tk`` a
polynomial of degree at most two in one coordinate. For such a term
``d^2/dx_k^2 [a exp(sum phi)] = a exp(sum phi) (phi_k'' + phi_k'^2)``, which gives the exact
Laplacian that the discrete operators are measured against in (5.2).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _square(scale: float, centre: float) -> tuple[float, float, float]:
    """Coefficients (p2, p1, p0) of the exponent -scale (9x - centre)^2."""
    return (-81.0 * scale, 18.0 * scale * centre, -scale * centre**2)


def _linear(offset: float) -> tuple[float, float, float]:
    """Coefficients (p2, p1, p0) of the exponent -(9x + offset) / 10."""
    return (0.0, -0.9, -offset / 10.0)


@dataclass(frozen=True)
class ExponentialSum:
    """``f(x) = sum_t amplitude_t exp(sum_k p2 x_k^2 + p1 x_k + p0)`` on points (N, d).

    ``terms`` holds, per term, the amplitude and one (p2, p1, p0) triple per coordinate.
    """

    name: str
    terms: tuple[tuple[float, tuple[tuple[float, float, float], ...]], ...]

    @property
    def dim(self) -> int:
        return len(self.terms[0][1])

    def __call__(self, points) -> np.ndarray:
        """Values f(x_i), shape (N,)."""
        x = self._points(points)
        return sum(a * np.exp(self._exponent(x, poly)) for a, poly in self.terms)

    def laplacian(self, points) -> np.ndarray:
        """Exact Laplacian sum_k d^2 f / dx_k^2 at the points, shape (N,)."""
        x = self._points(points)
        out = np.zeros(x.shape[0])
        for a, poly in self.terms:
            curvature = sum(2.0 * p2 + (2.0 * p2 * x[:, k] + p1) ** 2 for k, (p2, p1, _) in enumerate(poly))
            out += a * np.exp(self._exponent(x, poly)) * curvature
        return out

    def _points(self, points) -> np.ndarray:
        x = np.asarray(points, dtype=float)
        if x.ndim != 2 or x.shape[1] != self.dim:
            raise ValueError(f"{self.name} takes points of shape (N, {self.dim}) (got {x.shape})")
        return x

    @staticmethod
    def _exponent(x: np.ndarray, poly) -> np.ndarray:
        return sum(p2 * x[:, k] ** 2 + p1 * x[:, k] + p0 for k, (p2, p1, p0) in enumerate(poly))


FRANKE_2D = ExponentialSum(
    "franke_2d",
    (
        (0.75, (_square(0.25, 2.0), _square(0.25, 2.0))),
        (0.75, (_square(1.0 / 49.0, -1.0), _linear(1.0))),
        (0.5, (_square(0.25, 7.0), _square(0.25, 3.0))),
        (-0.2, (_square(1.0, 4.0), _square(1.0, 7.0))),
    ),
)
"""Franke's bivariate function, equation (5.1)."""

FRANKE_3D = ExponentialSum(
    "franke_3d",
    (
        (0.75, (_square(0.25, 2.0), _square(0.25, 2.0), _square(0.25, 2.0))),
        (0.75, (_square(1.0 / 49.0, -1.0), _linear(1.0), _linear(1.0))),
        (0.5, (_square(0.25, 7.0), _square(0.25, 3.0), _square(0.25, 5.0))),
        (-0.2, (_square(1.0, 4.0), _square(1.0, 7.0), _square(1.0, 5.0))),
    ),
)
"""The trivariate Franke function: (5.1) with a third factor in each term."""


def franke(dim: int) -> ExponentialSum:
    """Franke's test function in ``dim`` = 2 or 3 dimensions."""
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3 (got {dim})")
    return FRANKE_2D if dim == 2 else FRANKE_3D
