"""Error measures against reference data, and the validation charts (thesis chapter 5).

Error measures take plain arrays and return dicts of floats, so studies can tabulate them.
Charts draw on Matplotlib's Agg canvas (no display needed; pyplot's state is left alone),
write one PNG at 150 dpi and return
its path; each has axis labels with units, a legend and a title naming the experiment and
its source. Reference curves come from :mod:`greenwater.validation.reference`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from greenwater.validation import reference

__all__ = [
    "surge_front_error",
    "pressure_peak_and_impulse",
    "first_crossing",
    "oscillation_index",
    "signal_noise",
    "profile_error",
    "plot_surge_front",
    "plot_lobovsky_pressure",
    "plot_cavity_profiles",
    "plot_error_vs_cost",
    "plot_time_series",
    "DPI",
]

DPI = 150

# ----------------------------------------------------------------------------- helpers


def _as_series(x, y, what: str) -> tuple[np.ndarray, np.ndarray]:
    """Two 1D float arrays of equal length, sorted (stably) by x."""
    x = np.asarray(x, dtype=float).ravel()
    y = np.asarray(y, dtype=float).ravel()
    if x.shape != y.shape:
        raise ValueError(f"{what}: abscissa and values differ in length ({x.size} vs {y.size})")
    if x.size == 0:
        raise ValueError(f"{what}: empty series")
    order = np.argsort(x, kind="stable")
    return x[order], y[order]


def _window(t: np.ndarray, p: np.ndarray, t_window) -> tuple[np.ndarray, np.ndarray]:
    """The part of (t, p) inside ``t_window = (t0, t1)`` (None: all of it). Window bounds
    inside the series are added as samples by linear interpolation, so integrals do not
    depend on how the samples fall against the bounds."""
    if t_window is None:
        return t, p
    t0, t1 = (float(v) for v in t_window)
    if not t1 > t0:
        raise ValueError(f"t_window must be (t0, t1) with t1 > t0 (got {t_window!r})")
    inside = (t > t0) & (t < t1)
    tw, pw = [t[inside]], [p[inside]]
    if t[0] <= t0 <= t[-1]:
        tw.insert(0, np.array([t0]))
        pw.insert(0, np.array([np.interp(t0, t, p)]))
    if t[0] <= t1 <= t[-1]:
        tw.append(np.array([t1]))
        pw.append(np.array([np.interp(t1, t, p)]))
    tw, pw = np.concatenate(tw), np.concatenate(pw)
    if tw.size == 0:
        raise ValueError(f"t_window {t_window!r} does not overlap the series [{t[0]}, {t[-1]}]")
    return tw, pw


def _trapezoid(t: np.ndarray, p: np.ndarray) -> float:
    if t.size < 2:
        return 0.0
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))


def _errors(sim: np.ndarray, ref: np.ndarray) -> dict:
    e = sim - ref
    return {
        "rms": float(np.sqrt(np.mean(e**2))),
        "max_abs": float(np.max(np.abs(e))),
    }


# ----------------------------------------------------------------------------- error measures


def surge_front_error(T_sim, Z_sim, T_ref, Z_ref, T_max: float = 3.0) -> dict:
    """Error of a simulated dam-break surge front against a reference (e.g. Martin & Moyce).

    The simulated front Z_sim(T_sim) (sorted by T, linearly interpolated) is evaluated at the
    reference times T_i that the simulation covers, up to T_max:
    ``min(T_sim) <= T_i <= min(T_max, max(T_sim))``. With e_i = Z_sim(T_i) -
    Z_ref,i over those n points:

        rms = sqrt( (1/n) sum e_i^2 ),   max_abs = max |e_i|,
        mean_relative = (1/n) sum |e_i| / |Z_ref,i|.

    Use the non-dimensional variables of the references (T = t sqrt(2g/a), Z = x/a).

    Returns:
        dict(rms, max_abs, mean_relative, n_points); the errors are NaN when no reference
        point lies in the compared range (n_points = 0).
    """
    Ts, Zs = _as_series(T_sim, Z_sim, "simulated surge front")
    Tr, Zr = _as_series(T_ref, Z_ref, "reference surge front")
    sel = (Tr >= Ts[0]) & (Tr <= min(float(T_max), Ts[-1]))
    n = int(np.count_nonzero(sel))
    if n == 0:
        return {"rms": math.nan, "max_abs": math.nan, "mean_relative": math.nan, "n_points": 0}
    Zi = np.interp(Tr[sel], Ts, Zs)
    out = _errors(Zi, Zr[sel])
    out["mean_relative"] = float(np.mean(np.abs(Zi - Zr[sel]) / np.abs(Zr[sel])))
    out["n_points"] = n
    return out


def _crossing_before(t: np.ndarray, p: np.ndarray, i_peak: int, level: float) -> float:
    """Last time before sample ``i_peak`` at which p rises through ``level`` (linear
    interpolation between samples); NaN if p is at or above the level from the start."""
    below = np.nonzero(p[:i_peak] < level)[0]
    if below.size == 0:
        return math.nan
    j = int(below[-1])  # p[j] < level <= p[j+1], j + 1 <= i_peak
    return float(t[j] + (level - p[j]) * (t[j + 1] - t[j]) / (p[j + 1] - p[j]))


def pressure_peak_and_impulse(t, p, t_window=None) -> dict:
    """Peak, impulse and rise time of a pressure signal (e.g. an impact on a wall).

    Over the window ``t_window = (t0, t1)`` (default: the whole series; bounds inside the
    series are added as linearly interpolated samples):

        peak   = max p(t),   t_peak = the (first) time of that maximum,
        impulse = integral_{t0}^{t1} p dt by the trapezoidal rule
                = sum_k (p_k + p_{k+1}) / 2 (t_{k+1} - t_k),
        rise_time = t_90 - t_10,

    where t_10 and t_90 are the last times before t_peak at which p rises through 10 % and
    90 % of the peak (linear interpolation between samples; levels relative to zero, so use
    gauge pressure). For p = A sin(pi t / T) on [0, T]: impulse = 2 A T / pi and rise_time =
    (T / pi)(asin 0.9 - asin 0.1).

    Returns:
        dict(peak, t_peak, impulse, rise_time, t_10, t_90) in the units of the inputs
        (e.g. Pa, s, Pa s); rise_time, t_10, t_90 are NaN when the signal does not rise
        through the level inside the window, or the peak is not positive.
    """
    ts, ps = _as_series(t, p, "pressure signal")
    tw, pw = _window(ts, ps, t_window)
    i = int(np.argmax(pw))
    peak = float(pw[i])
    if peak > 0:
        t10 = _crossing_before(tw, pw, i, 0.1 * peak)
        t90 = _crossing_before(tw, pw, i, 0.9 * peak)
    else:
        t10 = t90 = math.nan
    return {
        "peak": peak,
        "t_peak": float(tw[i]),
        "impulse": _trapezoid(tw, pw),
        "rise_time": t90 - t10,
        "t_10": t10,
        "t_90": t90,
    }


def first_crossing(t, p, level, t_window=None) -> float:
    """The first time in ``t_window`` at which p rises through ``level`` (linear interpolation
    between samples; NaN if it never does). For an impact signal with level = a fraction of the
    experimental peak, the arrival time of the impact, which unlike t_peak does not jump between
    the spikes of a noisy signal."""
    ts, ps = _as_series(t, p, "pressure signal")
    tw, pw = _window(ts, ps, t_window)
    above = np.nonzero(pw >= level)[0]
    if above.size == 0:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(tw[0])
    return float(tw[k - 1] + (level - pw[k - 1]) * (tw[k] - tw[k - 1]) / (pw[k] - pw[k - 1]))


def oscillation_index(t, p, t_window=None) -> float:
    """Spurious-oscillation measure of a pressure signal over ``t_window = (t0, t1)``
    (None: the whole series):

        OI = TV / (2 (max p - min p)),   TV = sum_k |p_{k+1} - p_k|  (total variation).

    A single smooth hump that rises from its minimum to the peak and falls back to the same
    level has TV = 2 (max - min), so OI = 1; every extra wiggle of amplitude a adds about 2a
    to TV, so high-frequency (e.g. pressure-projection) noise pushes OI well above 1. OI is
    at least 1/2 (a monotonic ramp), and below 1 when the signal ends above its minimum.
    Sampling matters: compare signals at similar sampling rates, or resample first.

    Returns:
        OI (dimensionless); NaN for a constant signal.
    """
    ts, ps = _as_series(t, p, "pressure signal")
    _, pw = _window(ts, ps, t_window)
    span = float(np.max(pw) - np.min(pw))
    if span == 0.0:
        return math.nan
    return float(np.sum(np.abs(np.diff(pw))) / (2.0 * span))


def signal_noise(t, p, t_window=None, smoothing=2e-3, sample=1e-4) -> float:
    """Fast content of a pressure signal over ``t_window``: the rms of p minus its running mean
    over ``smoothing`` seconds, p resampled (linearly) every ``sample`` seconds first so that
    signals with different (or adaptive) steps compare.

    A signal that is smooth on the scale of ``smoothing`` gives (nearly) 0: the Lobovsky
    experiment's sensor-1 record gives 6 Pa over 0.43-0.50 s against a 9 kPa peak; a
    step-to-step flip of amplitude a gives about a. Unlike the oscillation index it does not
    grow with the number of wiggles, only with their amplitude.

    Returns:
        the rms, in the units of p; NaN when the window holds less than three smoothing lengths.
    """
    ts, ps = _as_series(t, p, "pressure signal")
    tw, _ = _window(ts, ps, t_window)
    k = max(1, int(round(smoothing / sample)))
    grid = np.arange(tw[0], tw[-1], sample)
    if grid.size < 3 * k:
        return math.nan
    q = np.interp(grid, ts, ps)
    mean = np.convolve(q, np.ones(k) / k, mode="same")
    return float(np.sqrt(np.mean((q - mean)[k:-k] ** 2)))


def profile_error(x_sim, v_sim, x_ref, v_ref) -> dict:
    """Error of a simulated velocity profile against reference points (e.g. Ghia et al.).

    The simulated profile v_sim(x_sim) (sorted, linearly interpolated) is evaluated at the
    reference abscissae x_i inside [min x_sim, max x_sim] (no extrapolation; points outside
    are left out); with e_i = v_sim(x_i) - v_ref,i over those n points:

        rms = sqrt( (1/n) sum e_i^2 ),   max_abs = max |e_i|.

    Returns:
        dict(rms, max_abs, n_points); NaN errors when n_points = 0.
    """
    xs, vs = _as_series(x_sim, v_sim, "simulated profile")
    xr, vr = _as_series(x_ref, v_ref, "reference profile")
    sel = (xr >= xs[0]) & (xr <= xs[-1])
    n = int(np.count_nonzero(sel))
    if n == 0:
        return {"rms": math.nan, "max_abs": math.nan, "n_points": 0}
    out = _errors(np.interp(xr[sel], xs, vs), vr[sel])
    out["n_points"] = n
    return out


# ----------------------------------------------------------------------------- charts


def _figure(ncols: int = 1, figsize=(6.4, 4.8)):
    """A Figure on the Agg canvas and its axes. Pyplot is not used, so the charts neither
    need a display nor change the backend or figure state of the caller's session."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, ncols)
    return fig, axes


def _save(fig, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI, format="png")
    return path


def _lines(ax, series, what: str) -> None:
    for item in series:
        if len(item) != 3:
            raise ValueError(f"{what}: each series must be (label, x, y) (got {len(item)} items)")
        label, x, y = item
        xs, ys = _as_series(x, y, f"{what} {label!r}")
        ax.plot(xs, ys, "-", lw=1.5, label=str(label))


def plot_surge_front(series: Sequence, path, *, T_max: float = 3.0, title: str | None = None) -> Path:
    """Dam-break surge front Z = x/a against T = t sqrt(2g/a) (column height/width n^2 = 2):
    simulated curves as lines, Martin & Moyce (1952, Table 2) and Koshizuka & Oka (1996) as
    markers, for 0 <= T <= T_max.

    Args:
        series: list of (label, T, Z), non-dimensional.
        path: output PNG.
    Returns:
        the path of the PNG written.
    """
    fig, ax = _figure()
    _lines(ax, series, "surge front")
    Tm, Zm = reference.martin_moyce_surge_front()
    Tk, Zk = reference.koshizuka_oka_surge_front()
    ax.plot(Tm, Zm, "o", mfc="none", color="k", label="Martin & Moyce 1952 (Table 2, experiment)")
    ax.plot(Tk, Zk, "s", mfc="none", color="tab:red", label="Koshizuka & Oka 1996 (experiment)")
    ax.set_xlim(0.0, T_max)
    zmax = max([float(np.max(Zm[Tm <= T_max], initial=1.0)), float(np.max(Zk[Tk <= T_max], initial=1.0))]
               + [float(np.max(np.asarray(s[2])[np.asarray(s[1]) <= T_max], initial=1.0)) for s in series])
    ax.set_ylim(0.9, 1.05 * zmax)
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$ [-]")
    ax.set_ylabel(r"$Z = x/a$ [-]")
    ax.set_title(title or "Dam break, $n^2 = 2$: surge front\n(Martin & Moyce 1952; Koshizuka & Oka 1996)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    return _save(fig, path)


def plot_lobovsky_pressure(series: Sequence, sensor, path, time_shift: float = 0.0, *,
                           t_range: tuple[float, float] | None = None, title: str | None = None) -> Path:
    """Wall pressure at a sensor of the Lobovsky et al. (2014) dam break, H = 300 mm: the
    experimental single event (20 kHz) and, for sensor 2, the median over ~100 repetitions
    with the 2.5-97.5 % band shaded; simulated curves as lines.

    Args:
        series: list of (label, t [s], p [Pa]).
        sensor: 1, 2 (or "2L", 3, 4: single event only).
        path: output PNG.
        time_shift: added to every simulated time before plotting (t + time_shift), to put
            the simulation on the experiment's time origin (e.g. to account for the gate).
        t_range: x-axis range [s]; default the span of the experimental record.
    Returns:
        the path of the PNG written.
    """
    key = str(sensor).upper()
    te, pe = reference.lobovsky_pressure(key)
    height_mm = reference.LOBOVSKY_SENSORS[key][1] * 1e3
    fig, ax = _figure(figsize=(7.2, 4.8))
    if key == "2":
        tb, med, lo, hi = reference.lobovsky_sensor2_band()
        ax.fill_between(tb, lo, hi, color="0.8", lw=0, label="experiment 2.5-97.5 % band (~100 runs)")
        ax.plot(tb, med, "-", color="0.35", lw=1.0, label="experiment median")
    ax.plot(te, pe, "-", color="k", lw=0.6, label="experiment single event")
    shifted = [(label, np.asarray(t, dtype=float) + float(time_shift), p) for label, t, p in series]
    if time_shift:
        shifted = [(f"{label} (t {'+' if time_shift > 0 else '-'} {abs(time_shift):g} s)", t, p)
                   for label, t, p in shifted]
    _lines(ax, shifted, "Lobovsky pressure")
    ax.set_xlim(*(t_range or (float(te[0]), float(te[-1]))))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p [Pa]")
    ax.set_title(title or f"Dam break H = 300 mm, sensor {key} (z = {height_mm:g} mm, downstream wall)\n"
                          "(Lobovsky et al. 2014)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize="small")
    return _save(fig, path)


def plot_cavity_profiles(series_u: Sequence, series_v: Sequence, path, *, re: int = 400,
                         title: str | None = None) -> Path:
    """Lid-driven cavity (unit square, lid speed 1) centreline profiles in two panels:
    u(y) on the vertical centreline x = 0.5 (u on the abscissa) and v(x) on the horizontal
    centreline y = 0.5; Ghia, Ghia & Shin (1982) at Reynolds number ``re`` as markers.

    Args:
        series_u: list of (label, y, u); series_v: list of (label, x, v); non-dimensional.
        path: output PNG.
    Returns:
        the path of the PNG written.
    """
    fig, (au, av) = _figure(2, figsize=(10.0, 4.8))
    for item in series_u:
        label, y, u = item
        ys, us = _as_series(y, u, f"u profile {label!r}")
        au.plot(us, ys, "-", lw=1.5, label=str(label))
    yg, ug = reference.ghia_u_vertical(re)
    au.plot(ug, yg, "o", mfc="none", color="k", label=f"Ghia et al. 1982, Re = {re}")
    au.set_xlabel(r"$u / U_{lid}$ [-]")
    au.set_ylabel(r"$y / L$ [-]")
    au.set_title("u on the vertical centreline x = 0.5")
    _lines(av, series_v, "v profile")
    xg, vg = reference.ghia_v_horizontal(re)
    av.plot(xg, vg, "o", mfc="none", color="k", label=f"Ghia et al. 1982, Re = {re}")
    av.set_xlabel(r"$x / L$ [-]")
    av.set_ylabel(r"$v / U_{lid}$ [-]")
    av.set_title("v on the horizontal centreline y = 0.5")
    for ax in (au, av):
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    fig.suptitle(title or f"Lid-driven cavity, Re = {re} (Ghia, Ghia & Shin 1982)")
    return _save(fig, path)


def plot_error_vs_cost(points: Sequence, path, xlabel: str = "wall time [s]", ylabel: str = "error", *,
                       title: str | None = None) -> Path:
    """Speed against accuracy on log-log axes: one marker per (label, cost, error); points
    sharing a label (e.g. one method at several resolutions) are joined in order of cost.
    Points with a non-positive or non-finite cost or error cannot be shown and are left out.

    Args:
        points: list of (label, cost, error).
        path: output PNG.
        xlabel, ylabel: axis labels, with units.
        title: default "Accuracy against cost"; name the experiment and its reference.
    Returns:
        the path of the PNG written.
    """
    groups: dict[str, list[tuple[float, float]]] = {}
    for item in points:
        if len(item) != 3:
            raise ValueError(f"error vs cost: each point must be (label, cost, error) (got {len(item)} items)")
        label, c, e = item
        c, e = float(c), float(e)
        if math.isfinite(c) and math.isfinite(e) and c > 0 and e > 0:
            groups.setdefault(str(label), []).append((c, e))
    fig, ax = _figure()
    for label, pts in groups.items():
        pts.sort()
        ax.loglog([c for c, _ in pts], [e for _, e in pts], "o-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title or "Accuracy against cost")
    ax.grid(alpha=0.3, which="both")
    if groups:
        ax.legend(fontsize="small")
    return _save(fig, path)


def plot_time_series(series: Sequence, path, ylabel: str, xlabel: str = "t [s]", reference=None, *,
                     title: str | None = None) -> Path:
    """Generic time series: simulated curves as lines and an optional reference as markers.

    Args:
        series: list of (label, t, y).
        path: output PNG.
        ylabel, xlabel: axis labels, with units.
        reference: optional (label, t, y), e.g. an experiment; its label should name the source.
        title: name the experiment and its source (default "Time series").
    Returns:
        the path of the PNG written.
    """
    fig, ax = _figure(figsize=(7.2, 4.8))
    _lines(ax, series, "time series")
    if reference is not None:
        label, t, y = reference
        tr, yr = _as_series(t, y, f"reference {label!r}")
        ax.plot(tr, yr, "o", ms=3, mfc="none", color="k", label=str(label))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title or "Time series")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    return _save(fig, path)
