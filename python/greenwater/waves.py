"""Wave theories: the far-field solutions a small meshless domain is fed from (thesis §2.6, §3.9).

Every wave is usable on its own, to plot or check it::

    import greenwater as gw
    w = gw.waves.Airy(height=0.2196, period=1.56, depth=1.5)
    w.wavelength                        # m, from the dispersion relation (2.45)
    w.elevation(points, t)              # (N,) m above the still-water level
    w.velocity(points, t)               # (N, d) m/s
    w.acceleration(points, t)           # (N, d) m/s^2, the local du/dt
    w.dynamic_pressure(points, t)       # (N,) Pa, the pressure beyond hydrostatics, p + rho g z

``points`` is an (N, d) array, d = 2 (x, z) or 3 (x, y, z): horizontal coordinates first, the last
one up from the still-water level; the floor is at -depth. A regular wave travels along
``direction`` (radians from +x, in the horizontal plane) with phase k x - omega t + phase, so
eta = H/2 cos(phase) at x = 0, t = 0 when ``phase`` is 0 (a crest). SI units throughout.

Theories: :class:`Airy` (linear, (2.43)-(2.47)), :class:`Stokes2` (second order), :class:`Fenton`
(steep regular waves up to breaking: the stream function's Fourier approximation), :class:`Lattice`
(a field given on a lattice of nodes and times, or a Python function sampled onto one: the hook for
a far-field solver), :class:`Irregular`
(a linear sea from a JONSWAP or Pierson-Moskowitz spectrum, random phases from a seed, or from given
components) and :class:`Current` (uniform). Above the still-water level linear kinematics are
stretched by Wheeler's (2.48) unless ``stretching="none"``.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from greenwater import _core

__all__ = ["Airy", "Stokes2", "Fenton", "Irregular", "Lattice", "Current", "Sum", "Ramped", "wavenumber", "spectral_density",
           "mean_mass_flux", "with_return_current", "momentum_source_amplitude", "momentum_source_components",
           "WaveField", "from_case"]

_w = _core.waves
STANDARD_GRAVITY = 9.80665
STRETCHINGS = ("wheeler", "none")
SPECTRA = ("jonswap", "pierson_moskowitz")


def _positive(name: str, value, unit: str, allow_zero: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number in {unit}, got {value!r}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise ValueError(f"{name} must be {'>= 0' if allow_zero else '> 0'} {unit}, got {value!r}")
    return v


def _finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def _choice(name: str, value, options) -> str:
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}, got {value!r}")
    return value


def wavenumber(omega: float, depth: float, gravity: float = STANDARD_GRAVITY) -> float:
    """k with k tanh(k d) = omega^2 / g, eq. (2.45)."""
    return _w.wavenumber(_positive("omega", omega, "rad/s"), _positive("depth", depth, "m"),
                         _positive("gravity", gravity, "m/s^2"))


def spectral_density(omega, hs: float, tp: float, spectrum: str = "jonswap", gamma: float = 3.3) -> np.ndarray:
    """One-sided spectral density S(omega) in m^2 s, scaled so that m0 = hs^2 / 16.

    JONSWAP with peak enhancement ``gamma`` (sigma 0.07 below the peak, 0.09 above) or
    Pierson-Moskowitz (``gamma`` ignored)."""
    _choice("spectrum", spectrum, SPECTRA)
    w = np.asarray(omega, dtype=float)
    g = 1.0 if spectrum == "pierson_moskowitz" else _positive("gamma", gamma, "")
    s = _w.spectral_density(spectrum, w.ravel().tolist(), _positive("hs", hs, "m", True), _positive("tp", tp, "s"), g)
    return np.asarray(s).reshape(w.shape)


class WaveField:
    """Common evaluation over (N, d) points; subclasses hold the compiled theory in ``_field``."""

    _field = None
    depth: float = math.inf

    def _points(self, points) -> tuple[np.ndarray, int, bool]:
        p = np.asarray(points, dtype=float)
        single = p.ndim == 1
        if single:
            p = p[None, :]
        if p.ndim != 2 or p.shape[1] not in (2, 3):
            raise ValueError(f"points must be an (N, 2) or (N, 3) array (horizontal coordinates first, the last "
                             f"one up), got shape {np.shape(points)}")
        d = p.shape[1]
        xyz = p if d == 3 else np.column_stack([p[:, 0], np.zeros(len(p)), p[:, 1]])
        return np.ascontiguousarray(xyz), d, single

    @staticmethod
    def _vectors(v: np.ndarray, d: int, single: bool) -> np.ndarray:
        out = v if d == 3 else v[:, [0, 2]]
        return out[0] if single else out

    def elevation(self, points, t: float) -> np.ndarray:
        """Free-surface elevation (m) above the still-water level at the points' horizontal positions."""
        x, _, single = self._points(points)
        e = self._field.elevation(x, float(t))
        return e[0] if single else e

    def velocity(self, points, t: float) -> np.ndarray:
        """Fluid velocity (m/s), one row per point, as many components as the points have."""
        x, d, single = self._points(points)
        return self._vectors(self._field.velocity(x, float(t)), d, single)

    def acceleration(self, points, t: float) -> np.ndarray:
        """Local acceleration du/dt (m/s^2) at fixed points."""
        x, d, single = self._points(points)
        return self._vectors(self._field.acceleration(x, float(t)), d, single)

    def dynamic_pressure(self, points, t: float, density: float = 1000.0) -> np.ndarray:
        """The pressure beyond hydrostatics, p + rho g z (Pa)."""
        x, _, single = self._points(points)
        p = _positive("density", density, "kg/m^3") * self._field.dynamic_pressure(x, float(t))
        return p[0] if single else p

    def __add__(self, other: "WaveField") -> "Sum":
        """The two fields superposed (a wave on a current): ``Airy(...) + Current([0.2, 0])``."""
        if not isinstance(other, WaveField):
            return NotImplemented
        return Sum(self, other)


class Sum(WaveField):
    """Fields superposed: elevations, velocities, accelerations and dynamic pressures add (a wave on a
    current, or a wave and the return current of ``with_return_current``). ``parts``: the fields."""

    def __init__(self, *fields: WaveField):
        parts = []
        for f in fields:
            if not isinstance(f, WaveField):
                raise ValueError(f"Sum: every part must be a greenwater.waves field, got {f!r}")
            parts += f.parts if isinstance(f, Sum) else [f]
        if not parts:
            raise ValueError("Sum: give at least one field")
        self.parts = parts
        self.depth = min(p.depth for p in parts)
        self._field = _w.Sum([p._field for p in parts])

    def __repr__(self) -> str:
        return " + ".join(repr(p) for p in self.parts)


class Ramped(WaveField):
    """A field grown in from rest over ``duration`` seconds by a half-cosine, (1 - cos(pi t / duration)) / 2:
    elevation, velocity and dynamic pressure scaled by it (the acceleration gets the ramp's rate
    times the velocity too). A far field switched on at full strength at t = 0 would jolt still water.
    ``field``: the field ramped; its attributes (height, period, ...) are read through."""

    def __init__(self, field: WaveField, duration: float):
        if not isinstance(field, WaveField):
            raise ValueError(f"Ramped: field must be a greenwater.waves field, got {field!r}")
        self.field = field
        self.duration = _positive("Ramped: duration", duration, "s", allow_zero=True)
        self.depth = field.depth
        self._field = _w.Ramp(field._field, self.duration)

    def factor(self, t: float) -> float:
        """The ramp's factor at time t."""
        return float(self._field.factor(float(t)))

    def __getattr__(self, name):
        if name.startswith("_") or name == "field":
            raise AttributeError(name)
        return getattr(self.field, name)

    def __repr__(self) -> str:
        return f"Ramped({self.field!r}, duration={self.duration:g})"


def mean_mass_flux(wave: WaveField, period: float, depth: float | None = None, direction: float = 0.0,
                   samples: int = 64, levels: int = 400) -> float:
    """The mean volume transport per unit width (m^2/s) of a periodic field through a vertical section
    at the origin along ``direction`` (radians from +x): the integral of the velocity from the floor
    to the surface, averaged over one period (for a regular wave of any theory the Stokes transport
    of its crests, e.g. Airy's g H^2 / (8 c) to leading order)."""
    period = _positive("mean_mass_flux: period", period, "s")
    depth = _positive("mean_mass_flux: depth", depth if depth is not None else wave.depth, "m")
    e = np.array([math.cos(direction), math.sin(direction), 0.0])
    flux = 0.0
    for t in (np.arange(samples) + 0.5) * period / samples:
        eta = float(wave._field.elevation(np.zeros((1, 3)), float(t))[0])
        # the midpoint rule on (-d, eta)
        z = -depth + (np.arange(levels) + 0.5) * (depth + eta) / levels
        x = np.column_stack([np.zeros(levels), np.zeros(levels), z])
        flux += float(np.sum(wave._field.velocity(x, float(t)) @ e)) * (depth + eta) / levels
    return flux / samples


def with_return_current(wave: WaveField, period: float | None = None, depth: float | None = None,
                        direction: float | None = None) -> Sum:
    """The wave plus the uniform current -M / d along its direction that takes its mean mass transport
    M (``mean_mass_flux``) back, as the return flow of a closed tank does: the far field an inlet
    feeds no net volume from. Period, depth and direction default to the wave's own; an irregular
    sea's transport is averaged over 256 peak periods."""
    samples, levels = 64, 400
    if period is None and getattr(wave, "tp", None):
        period, samples, levels = 256 * wave.tp, 4096, 100
    period = period if period is not None else getattr(wave, "period", None)
    direction = direction if direction is not None else getattr(wave, "direction", 0.0)
    depth = depth if depth is not None else wave.depth
    if period is None:
        raise ValueError("with_return_current: the wave has no period; give one")
    m = mean_mass_flux(wave, period, depth, direction, samples=samples, levels=levels)
    u = -m / depth
    return Sum(wave, Current([u * math.cos(direction), u * math.sin(direction), 0.0]))


class _Periodic(WaveField):
    """What a regular wave of any theory reports: its wavelength, wavenumber, phase speed and
    steepness (the theory's own: linear for Airy and Stokes2, nonlinear for Fenton)."""

    height: float

    @property
    def wavelength(self) -> float:
        """m."""
        return self._field.wavelength

    @property
    def wavenumber(self) -> float:
        return self._field.wavenumber

    @property
    def phase_speed(self) -> float:
        """lambda / T (m/s)."""
        return self._field.phase_speed

    @property
    def steepness(self) -> float:
        """H / lambda; Le Mehaute: linear theory is strictly valid below 0.0062, breaking near 0.142 tanh(kd)."""
        return self.height / self.wavelength


class _Regular(_Periodic):
    _theory = None

    def __init__(self, height: float, period: float, depth: float, direction: float = 0.0, phase: float = 0.0,
                 stretching: str = "wheeler", gravity: float = STANDARD_GRAVITY):
        name = type(self).__name__
        self.height = _positive(f"{name}: height", height, "m", allow_zero=True)
        self.period = _positive(f"{name}: period", period, "s")
        self.depth = _positive(f"{name}: depth", depth, "m")
        self.direction = _finite(f"{name}: direction", direction)
        self.phase = _finite(f"{name}: phase", phase)
        self.stretching = _choice(f"{name}: stretching", stretching, STRETCHINGS)
        self.gravity = _positive(f"{name}: gravity", gravity, "m/s^2")
        self._field = self._theory(self.height, self.period, self.depth, self.direction, self.phase, self.stretching,
                                   self.gravity)

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(height={self.height:g}, period={self.period:g}, depth={self.depth:g}, "
                f"wavelength={self.wavelength:.4g})")


class Airy(_Regular):
    """Linear regular wave, thesis (2.43)-(2.47): eta = H/2 cos(k x - omega t + phase)."""

    _theory = _w.Airy


class Stokes2(_Regular):
    """Stokes second-order regular wave (Dean & Dalrymple 1991): sharper crests, flatter troughs, the
    same crest-to-trough height H; the kinematics are the expansion's (``stretching="none"`` is the
    default: the expansion holds up to the surface)."""

    _theory = _w.Stokes2

    def __init__(self, height: float, period: float, depth: float, direction: float = 0.0, phase: float = 0.0,
                 stretching: str = "none", gravity: float = STANDARD_GRAVITY):
        super().__init__(height, period, depth, direction, phase, stretching, gravity)

    @property
    def ursell(self) -> float:
        """H lambda^2 / d^3; Stokes second order is meant for Ursell numbers below ~26."""
        return self._field.ursell


class Fenton(_Periodic):
    """A steady regular wave of any steepness up to breaking: Fenton's Fourier approximation of the
    stream function (Rienecker & Fenton 1981; Fenton 1988) with ``order`` terms, solved by
    raschii (its collocation equations, Newton's method with steps in height), zero mean Eulerian
    current. ``depth`` is the mean depth, so the still-water level is the mean level. The wavelength
    and phase speed are the nonlinear ones (longer and faster than Airy's for a steep wave). Above
    the surface the kinematics are the surface's."""

    def __init__(self, height: float, period: float, depth: float, direction: float = 0.0, phase: float = 0.0,
                 order: int = 10, gravity: float = STANDARD_GRAVITY):
        self.height = _positive("Fenton: height", height, "m")
        self.period = _positive("Fenton: period", period, "s")
        self.depth = _positive("Fenton: depth", depth, "m")
        self.direction = _finite("Fenton: direction", direction)
        self.phase = _finite("Fenton: phase", phase)
        self.gravity = _positive("Fenton: gravity", gravity, "m/s^2")
        if not isinstance(order, (int, np.integer)) or isinstance(order, bool) or not 2 <= order <= 50:
            raise ValueError(f"Fenton: order must be an integer from 2 to 50 (the number of Fourier terms), got {order!r}")
        self.order = int(order)
        import warnings

        import raschii

        model, _ = raschii.get_wave_model("Fenton")
        k_airy = wavenumber(2 * math.pi / self.period, self.depth, self.gravity)
        limit = 0.142 * math.tanh(k_airy * self.depth) * 2 * math.pi / k_airy  # Miche, with Airy's wavelength
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                w = model(height=self.height, depth=self.depth, period=self.period, N=self.order, g=self.gravity)
        except Exception as e:  # raschii raises its own errors when Newton's method fails
            raise ValueError(f"Fenton: no steady wave of height {self.height:g} m and period {self.period:g} s in "
                             f"{self.depth:g} m of water ({e}); the breaking limit is near H = {limit:.3g} m "
                             f"(Miche): lower the height or raise the order") from None
        # the elevation's cosine series from the solution at its collocation points (crest to trough)
        x = np.asarray(w.data["x"], float)
        eta = np.asarray(w.data["eta"], float) - self.depth
        j = np.arange(len(x))
        E = np.linalg.solve(np.cos(np.outer(x, j) * w.k), eta)
        self._raschii = w
        self._field = _w.StreamFunctionWave(float(w.k), float(w.c), self.depth, [float(b) for b in w.data["B"][1:]],
                                            E.tolist(), float(w.data["R"]), self.direction, self.phase, self.gravity)

    @property
    def mass_flux(self) -> float:
        """The mean mass transport per unit width and density (m^2/s) under the wave, c d - Q (Q the
        volume flux in the wave's frame): what a closed tank returns as a current."""
        return float(self._field.phase_speed * self.depth - self._raschii.data["Q"])

    @property
    def phase_speed_zero_mass_flux(self) -> float:
        """The phase speed where the mean mass transport is zero (a closed wave tank): c - mass_flux / d."""
        return self.phase_speed - self.mass_flux / self.depth

    def __repr__(self) -> str:
        return (f"Fenton(height={self.height:g}, period={self.period:g}, depth={self.depth:g}, order={self.order}, "
                f"wavelength={self.wavelength:.4g})")


class Lattice(WaveField):
    """A far field given on a lattice and interpolated linearly between its nodes and times: what a
    potential-flow solver writes, or Python functions sampled onto nodes (:meth:`from_functions`).

    ``t`` (nt,) s; ``x`` (nx,), in 3D ``y`` (ny,), horizontal nodes; ``z`` (nz,), heights above the
    still-water level (the velocity's nodes), every axis increasing. ``elevation`` (nt, nx) or
    (nt, nx, ny) m; ``velocity`` (nt, nx, nz, 2) or (nt, nx, ny, nz, 3) m/s; ``dynamic_pressure``
    (the pressure beyond hydrostatics, Pa, the velocity's shape without its last axis) or None (0),
    for ``density`` kg/m^3. Outside the lattice a point gets the nearest node's values, so nodes
    should span the zone the field feeds, up to the highest crest."""

    def __init__(self, t, x, z, elevation, velocity, y=None, dynamic_pressure=None, density: float = 1000.0):
        t, x, z = (np.asarray(v, float).reshape(-1) for v in (t, x, z))
        d = 2 if y is None else 3
        y = np.zeros(1) if y is None else np.asarray(y, float).reshape(-1)
        nt, nx, ny, nz = len(t), len(x), len(y), len(z)
        horizontal = (nt, nx) if d == 2 else (nt, nx, ny)
        eta = np.asarray(elevation, float)
        if eta.shape != horizontal:
            raise ValueError(f"Lattice: elevation must have shape {horizontal} (t, x{', y' if d == 3 else ''}), "
                             f"got {eta.shape}")
        u = np.asarray(velocity, float)
        if u.shape != (*horizontal, nz, d):
            raise ValueError(f"Lattice: velocity must have shape {(*horizontal, nz, d)} "
                             f"(t, x{', y' if d == 3 else ''}, z, component), got {u.shape}")
        if d == 2:  # to (t, y, x, z, 3) with y of one node and v = 0
            eta = eta[:, None, :]
            u = np.stack([u[..., 0], np.zeros_like(u[..., 0]), u[..., 1]], axis=-1)[:, None]
        else:
            eta = eta.transpose(0, 2, 1)
            u = u.transpose(0, 2, 1, 3, 4)
        p = []
        if dynamic_pressure is not None:
            q = np.asarray(dynamic_pressure, float)
            if q.shape != (*horizontal, nz):
                raise ValueError(f"Lattice: dynamic_pressure must have shape {(*horizontal, nz)}, got {q.shape}")
            q = q[:, None] if d == 2 else q.transpose(0, 2, 1, 3)
            p = (q / _positive("Lattice: density", density, "kg/m^3")).reshape(-1).tolist()
        for name, a in (("elevation", eta), ("velocity", u)):
            if not np.all(np.isfinite(a)):
                raise ValueError(f"Lattice: {name} has values that are not finite")
        self.dimensions = d
        self.times, self.x, self.y, self.z = t, x, (y if d == 3 else None), z
        self._field = _w.LatticeField(t.tolist(), x.tolist(), y.tolist(), z.tolist(), eta.reshape(-1).tolist(),
                                      u.reshape(-1).tolist(), p)

    @classmethod
    def from_functions(cls, t, x, z, elevation, velocity, y=None, dynamic_pressure=None, density: float = 1000.0):
        """Samples Python functions onto the lattice: ``elevation(points, t)`` -> (N,) for (N, d)
        points at the still-water level, ``velocity(points, t)`` -> (N, d) and, if given,
        ``dynamic_pressure(points, t)`` -> (N,) Pa at the lattice's nodes (any greenwater.waves
        wave's methods have these signatures)."""
        t, x, z = (np.asarray(v, float).reshape(-1) for v in (t, x, z))
        if y is None:
            surface = np.column_stack([x, np.zeros_like(x)])
            X, Z = np.meshgrid(x, z, indexing="ij")
            nodes = np.column_stack([X.ravel(), Z.ravel()])
            shape = (len(x), len(z))
        else:
            y = np.asarray(y, float).reshape(-1)
            X, Y = np.meshgrid(x, y, indexing="ij")
            surface = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
            X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
            nodes = np.column_stack([X.ravel(), Y.ravel(), Z.ravel()])
            shape = (len(x), len(y), len(z))
        d = nodes.shape[1]
        eta = np.array([np.asarray(elevation(surface, ti), float).reshape(shape[:-1]) for ti in t])
        u = np.array([np.asarray(velocity(nodes, ti), float).reshape(*shape, d) for ti in t])
        p = None if dynamic_pressure is None else np.array(
            [np.asarray(dynamic_pressure(nodes, ti), float).reshape(shape) for ti in t])
        return cls(t, x, z, eta, u, y=y, dynamic_pressure=p, density=density)


class Current(WaveField):
    """A uniform current: no elevation, the same velocity everywhere."""

    def __init__(self, velocity: Sequence[float]):
        v = [_finite("Current: velocity", c) for c in np.atleast_1d(velocity)]
        if len(v) not in (2, 3):
            raise ValueError(f"Current: velocity must have 2 (u, w) or 3 (u, v, w) components, got {len(v)}")
        self.velocity_vector = np.array(v)
        u = v if len(v) == 3 else [v[0], 0.0, v[1]]
        self._field = _w.UniformCurrent(*u)


class Irregular(WaveField):
    """A linear irregular sea: the superposition of components (§2.6.2), Wheeler-stretched by the total
    elevation.

    From a spectrum: ``Irregular(hs=, tp=, depth=, spectrum="jonswap", gamma=3.3, components=200,
    seed=1)`` — frequencies equally spaced over ``frequency_range`` (rad/s; default 0.5 to 3 times
    the peak), amplitudes sqrt(2 S(omega) d_omega), phases uniform from ``seed``. From given
    components: :meth:`from_components`."""

    def __init__(self, hs: float, tp: float, depth: float, spectrum: str = "jonswap", gamma: float = 3.3,
                 components: int = 200, seed: int = 1, direction: float = 0.0,
                 frequency_range: tuple[float, float] | None = None, stretching: str = "wheeler",
                 gravity: float = STANDARD_GRAVITY):
        self.hs = _positive("Irregular: hs", hs, "m", allow_zero=True)
        self.tp = _positive("Irregular: tp", tp, "s")
        self.depth = _positive("Irregular: depth", depth, "m")
        self.spectrum = _choice("Irregular: spectrum", spectrum, SPECTRA)
        self.gamma = 1.0 if spectrum == "pierson_moskowitz" else _positive("Irregular: gamma", gamma, "")
        if not isinstance(components, (int, np.integer)) or not 1 <= components <= 100000:
            raise ValueError(f"Irregular: components must be an integer in [1, 100000], got {components!r}")
        if not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"Irregular: seed must be a non-negative integer, got {seed!r}")
        lo, hi = (0.0, 0.0) if frequency_range is None else (
            _positive("Irregular: frequency_range[0]", frequency_range[0], "rad/s"),
            _positive("Irregular: frequency_range[1]", frequency_range[1], "rad/s"))
        c = _w.sea_state(self.spectrum, self.hs, self.tp, self.depth, int(components), int(seed), self.gamma,
                         _finite("Irregular: direction", direction), lo, hi,
                         _positive("Irregular: gravity", gravity, "m/s^2"))
        self._init(c, self.depth, stretching, gravity)

    @classmethod
    def from_components(cls, amplitude, omega, phase, depth: float, direction=0.0, stretching: str = "wheeler",
                        gravity: float = STANDARD_GRAVITY) -> "Irregular":
        """A sea from given components: amplitudes (m), angular frequencies (rad/s), phases (rad) and
        directions (rad; one for all or one each)."""
        self = cls.__new__(cls)
        a, w, p = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (amplitude, omega, phase))
        if not (a.shape == w.shape == p.shape) or a.ndim != 1:
            raise ValueError("Irregular.from_components: amplitude, omega and phase need one entry per component")
        d = np.broadcast_to(np.asarray(direction, dtype=float), a.shape)
        self.depth = _positive("Irregular: depth", depth, "m")
        g = _positive("Irregular: gravity", gravity, "m/s^2")
        if np.any(w <= 0) or np.any(a < 0):
            raise ValueError("Irregular.from_components: omega must be > 0 rad/s and amplitude >= 0 m")
        k = [wavenumber(x, self.depth, g) for x in w]
        self.hs, self.tp, self.spectrum, self.gamma = 4 * math.sqrt(0.5 * float(np.sum(a * a))), None, None, None
        self._init({"amplitude": a.tolist(), "omega": w.tolist(), "wavenumber": k, "phase": p.tolist(),
                    "direction": d.tolist()}, self.depth, stretching, g)
        return self

    def _init(self, c: dict, depth: float, stretching: str, gravity: float):
        self.stretching = _choice("Irregular: stretching", stretching, STRETCHINGS)
        self.components = {k: np.asarray(v) for k, v in c.items()}
        self._field = _w.Irregular(c["amplitude"], c["omega"], c["wavenumber"], c["phase"], c["direction"], depth,
                                   self.stretching, float(gravity))

    @property
    def m0(self) -> float:
        """Variance of the elevation, sum a^2 / 2 (m^2)."""
        return 0.5 * float(np.sum(self.components["amplitude"] ** 2))


def from_case(spec: dict, gravity: float = STANDARD_GRAVITY) -> WaveField:
    """The wave of a validated case's ``waves`` section (greenwater.case; angles there in degrees), with
    its return current and ramp when the section asks for them."""
    theory = spec["theory"]
    common = {"depth": spec.get("depth"), "direction": math.radians(spec.get("direction") or 0.0), "gravity": gravity}
    if spec.get("stretching") is not None:
        common["stretching"] = spec["stretching"]
    if theory == "current":
        wave = Current(spec["velocity"])
    elif theory == "irregular":
        wave = Irregular(hs=spec["hs"], tp=spec["tp"], spectrum=spec["spectrum"], gamma=spec["gamma"],
                         components=spec["components"], seed=spec["seed"], **common)
    elif theory == "fenton":
        wave = Fenton(height=spec["height"], period=spec["period"], phase=math.radians(spec["phase"]),
                      order=spec["order"], **{k: v for k, v in common.items() if k != "stretching"})
    else:
        cls = {"airy": Airy, "stokes2": Stokes2}[theory]
        wave = cls(height=spec["height"], period=spec["period"], phase=math.radians(spec["phase"]), **common)
    if spec.get("return_current"):
        wave = with_return_current(wave)
    return Ramped(wave, spec["ramp"]) if spec.get("ramp") else wave


# ---- the internal wavemaker of Choi & Yoon (appendix I) ---------------------------------------------------

#: Nwogu's extended Boussinesq coefficients of appendix I: z_a = -0.53 d, lambda = (z_a/d)(z_a/(2d) + 1)
NWOGU_LAMBDA = -0.38955
NWOGU_LAMBDA1 = NWOGU_LAMBDA + 1.0 / 3.0


def momentum_source_amplitude(height: float, omega: float, depth: float, width: float, angle: float = 0.0,
                              gravity: float = STANDARD_GRAVITY) -> float:
    """Appendix I's source amplitude D (m/s) for a wave of height H and frequency omega:
    D = H (omega^2 - lambda_1 g k^4 d^3) cos(theta) / (omega I k [1 - lambda (k d)^2]),
    I = sqrt(pi / beta) exp(-k^2 / (4 beta)), beta = 20 / w^2, k from the linear dispersion relation."""
    w = _positive("momentum source: width", width, "m")
    om = _positive("momentum source: omega", omega, "rad/s")
    d = _positive("momentum source: depth", depth, "m")
    k = wavenumber(om, d, gravity)
    beta = 20.0 / (w * w)
    integral = math.sqrt(math.pi / beta) * math.exp(-k * k / (4 * beta))
    return (height * (om * om - NWOGU_LAMBDA1 * gravity * k ** 4 * d ** 3) * math.cos(angle)
            / (om * integral * k * (1 - NWOGU_LAMBDA * (k * d) ** 2)))


def momentum_source_components(wave: WaveField, width: float, gravity: float = STANDARD_GRAVITY) -> dict:
    """Appendix I's components (amplitude D_j, omega_j, phase eps_j) that make ``wave`` — a regular
    Airy or Stokes wave (one component, its first order) or an irregular sea (one per component,
    H_j = 2 a_j, eps_j = -phi_j) — on both sides of a source of the given width."""
    if isinstance(wave, Ramped):
        wave = wave.field
    if isinstance(wave, Irregular):
        c = wave.components
        omegas = [float(x) for x in c["omega"]]
        amps = [momentum_source_amplitude(2 * float(a), om, wave.depth, width, 0.0, gravity)
                for a, om in zip(c["amplitude"], omegas)]
        return {"amplitude": amps, "omega": omegas, "phase": [-float(p) for p in c["phase"]]}
    if isinstance(wave, _Regular):
        om = 2 * math.pi / wave.period
        return {"amplitude": [momentum_source_amplitude(wave.height, om, wave.depth, width, 0.0, gravity)],
                "omega": [om], "phase": [0.0]}
    raise ValueError(f"a momentum source makes Airy, Stokes2 or Irregular waves, got {wave!r}")


# ---- wavemakers (appendix H): Biesel's transfer functions -------------------------------------------

def piston_stroke(height: float, period: float, depth: float, gravity: float = STANDARD_GRAVITY) -> float:
    """Full stroke S (m) of a piston wavemaker that makes regular waves of height H far from it:
    H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) (Biesel; Dean & Dalrymple 1991, §6.3)."""
    k = wavenumber(2 * math.pi / _positive("period", period, "s"), depth, gravity)
    kd = k * depth
    return _positive("height", height, "m", True) / (2 * (math.cosh(2 * kd) - 1) / (math.sinh(2 * kd) + 2 * kd))


def flap_stroke(height: float, period: float, depth: float, gravity: float = STANDARD_GRAVITY) -> float:
    """Full stroke S (m) at the still-water level of a flap hinged at the floor:
    H / S = 4 sinh(kd) / (kd) (kd sinh kd - cosh kd + 1) / (sinh 2kd + 2kd) (Biesel)."""
    k = wavenumber(2 * math.pi / _positive("period", period, "s"), depth, gravity)
    kd = k * depth
    ratio = 4 * math.sinh(kd) / kd * (kd * math.sinh(kd) - math.cosh(kd) + 1) / (math.sinh(2 * kd) + 2 * kd)
    return _positive("height", height, "m", True) / ratio


def ramp(t, duration: float):
    """The wavemaker's start, 0 -> 1 as (1 - cos(pi t / duration)) / 2 over ``duration`` (s), then 1."""
    t = np.asarray(t, float)
    if duration <= 0:
        return np.ones_like(t)
    return np.where(t >= duration, 1.0, 0.5 * (1 - np.cos(np.pi * np.clip(t, 0, duration) / duration)))


def wavemaker_motion(kind: str, height: float, period: float, depth: float, end: float, ramp_periods: float = 2.0,
                     dimensions: int = 2, direction: float = 0.0, hinge_depth: float | None = None,
                     samples_per_period: int = 64, gravity: float = STANDARD_GRAVITY) -> dict:
    """The motion table {"time", "displacement" (N, d), "angle" (N,) or (N, 3) radians} of a piston
    (translation along ``direction``, radians from +x) or a flap (rotation about its hinge,
    ``hinge_depth`` below the still-water level [depth]; the top moves along +direction first) that
    makes waves of height H and period T, ramped in over ``ramp_periods`` periods."""
    _choice("wavemaker type", kind, ("piston", "flap"))
    T = _positive("period", period, "s")
    w = 2 * math.pi / T
    t = np.arange(0.0, float(end) + T, T / samples_per_period)
    r = ramp(t, ramp_periods * T)
    d = dimensions
    disp = np.zeros((len(t), d))
    angle = np.zeros(len(t)) if d == 2 else np.zeros((len(t), 3))
    if kind == "piston":
        x = 0.5 * piston_stroke(height, T, depth, gravity) * r * np.sin(w * t)
        disp[:, 0] = x * math.cos(direction)
        if d == 3:
            disp[:, 1] = x * math.sin(direction)
    else:
        dh = depth if hinge_depth is None else _positive("hinge_depth", hinge_depth, "m")
        theta = -np.arctan(0.5 * flap_stroke(height, T, depth, gravity) / dh) * r * np.sin(w * t)
        if d == 2:
            angle = theta
        else:  # about the horizontal axis (-sin, cos, 0) normal to the direction: the top moves along +direction
            angle[:, 0] = theta * math.sin(direction)
            angle[:, 1] = -theta * math.cos(direction)
    return {"time": t, "displacement": disp, "angle": angle}
