"""Wave records: incident and reflected waves from three probes (Mansard & Funke 1980), and the
wave height of a record. For users' own probe series as much as for greenwater's ``probes.csv``::

    greenwater waves reflection probes.csv --probes w0 w1 w2 --positions 6.0 6.4 7.1 --depth 1.0

Mansard & Funke: at each frequency of the record's spectrum the three probes' Fourier coefficients
B_p are fitted by least squares with an incident and a reflected wave,
B_p = Z_I exp(-i k x_p) + Z_R exp(+i k x_p), k from the dispersion relation (2.45). The reflection
coefficient is sqrt(sum |Z_R|^2 / sum |Z_I|^2) over the frequency band. Probe spacings: x12 near
lambda / 10, x13 between lambda / 6 and lambda / 3 and not lambda / 5 or 3 lambda / 10 (where the
fit is singular: frequencies with sin^2(k x12) + sin^2(k x13) + sin^2(k (x13 - x12)) below 0.1 are
left out and counted).
"""

from __future__ import annotations

import argparse
import csv
import math
import sys

import numpy as np

from greenwater.waves import STANDARD_GRAVITY, wavenumber

__all__ = ["reflection", "wave_height", "harmonic_height", "phase_profile", "spectrum", "significant_height", "main"]


def _uniform(t, eta, start, end, samples=None):
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    keep = (t >= start) & (t <= end) & np.isfinite(eta)
    t, eta = t[keep], eta[keep]
    if len(t) < 8:
        raise ValueError(f"the window [{start:g}, {end:g}] s holds {len(t)} samples; at least 8 are needed")
    n = samples or len(t)
    grid = np.linspace(t[0], t[-1], n)
    return grid, np.interp(grid, t, eta)


def reflection(t, elevations, positions, depth: float, start: float | None = None, end: float | None = None,
               period: float | None = None, band: tuple[float, float] = (0.5, 1.5),
               gravity: float = STANDARD_GRAVITY, wavenumber_scale: float = 1.0) -> dict:
    """Incident and reflected waves from three probe records (Mansard & Funke).

    t: times (s); elevations: three records of the free-surface elevation (m) at ``positions``
    (m along the wave's direction); [start, end]: the window analysed [the whole record; best a
    whole number of periods]; period: the regular wave's period (s) [the spectrum's peak]; band:
    the frequencies fitted, as multiples of the peak frequency; wavenumber_scale: the waves'
    wavenumber over the linear one (a steep wave, or a solver, whose phase speed differs: a 4 %
    error in k reads as ~3 % reflection at the usual spacings; :func:`phase_profile` measures it).

    Returns {"reflection_coefficient", "incident_height", "reflected_height" (m, from the band's
    energy: 2 sqrt(2 m0)), "peak_period", "frequencies", "incident", "reflected" (amplitudes per
    frequency), "left_out" (singular frequencies)}."""
    eta = [np.asarray(e, float) for e in elevations]
    x = np.asarray(positions, float)
    if len(eta) != 3 or x.shape != (3,):
        raise ValueError("reflection needs three probe records and their three positions")
    if not (np.all(np.diff(np.sort(x)) > 0)):
        raise ValueError(f"the probe positions must differ, got {x.tolist()}")
    t = np.asarray(t, float)
    t0 = t[0] if start is None else float(start)
    t1 = t[-1] if end is None else float(end)
    if not t1 > t0:
        raise ValueError(f"the window's end ({t1:g} s) must come after its start ({t0:g} s)")
    n = int(np.sum((t >= t0) & (t <= t1)))
    series = [_uniform(t, e, t0, t1, n) for e in eta]
    grid = series[0][0]
    dt = grid[1] - grid[0]
    spectra = np.array([np.fft.rfft(s - s.mean()) for _, s in series]) * (2.0 / len(grid))  # amplitudes
    f = np.fft.rfftfreq(len(grid), dt)
    if period is None:
        power = np.sum(np.abs(spectra) ** 2, axis=0)
        fp = f[1:][np.argmax(power[1:])]
    else:
        fp = 1.0 / float(period)
    sel = np.nonzero((f >= band[0] * fp) & (f <= band[1] * fp) & (f > 0))[0]
    zi, zr, used, left_out = [], [], [], 0
    for j in sel:
        k = wavenumber_scale * wavenumber(2 * math.pi * f[j], depth, gravity)
        x12, x13 = x[1] - x[0], x[2] - x[0]
        if math.sin(k * x12) ** 2 + math.sin(k * x13) ** 2 + math.sin(k * (x13 - x12)) ** 2 < 0.1:
            left_out += 1
            continue
        a = np.column_stack([np.exp(-1j * k * x), np.exp(1j * k * x)])
        z, *_ = np.linalg.lstsq(a, spectra[:, j], rcond=None)
        zi.append(abs(z[0]))
        zr.append(abs(z[1]))
        used.append(f[j])
    if not used:
        raise ValueError("no frequency of the band could be fitted: the probe spacing is singular there "
                         "(see greenwater.wave_analysis for the spacings to use)")
    zi, zr = np.array(zi), np.array(zr)
    ei, er = float(np.sum(zi ** 2) / 2), float(np.sum(zr ** 2) / 2)  # m0 of each wave in the band
    return {"reflection_coefficient": math.sqrt(er / ei) if ei > 0 else math.nan,
            "incident_height": 2 * math.sqrt(2 * ei), "reflected_height": 2 * math.sqrt(2 * er),
            "peak_period": 1.0 / fp, "frequencies": np.array(used), "incident": zi, "reflected": zr,
            "left_out": left_out}


def wave_height(t, eta, start: float | None = None, end: float | None = None, period: float | None = None) -> float:
    """Mean zero-up-crossing wave height (m) of a record over [start, end]; with ``period``, the mean
    crest-to-trough height over the window's whole periods instead."""
    t = np.asarray(t, float)
    e = np.asarray(eta, float)
    t0 = t[0] if start is None else start
    t1 = t[-1] if end is None else end
    keep = (t >= t0) & (t <= t1) & np.isfinite(e)
    t, e = t[keep], e[keep]
    if period:
        heights = []
        k = 0
        while t0 + (k + 1) * period <= t1 + 1e-12:
            w = (t >= t0 + k * period) & (t < t0 + (k + 1) * period)
            if np.any(w):
                heights.append(e[w].max() - e[w].min())
            k += 1
        return float(np.mean(heights)) if heights else math.nan
    e = e - e.mean()
    up = np.nonzero((e[:-1] < 0) & (e[1:] >= 0))[0]
    heights = [e[a:b + 1].max() - e[a:b + 1].min() for a, b in zip(up[:-1], up[1:])]
    return float(np.mean(heights)) if heights else math.nan


def harmonic_height(t, eta, period: float, start: float, end: float, harmonics: int = 3) -> float:
    """Twice the first harmonic's amplitude (m) of a record over [start, end], from a least-squares
    fit of a mean and ``harmonics`` harmonics of 1 / period: the height of a linear or Stokes
    second-order wave (whose second harmonic moves crest and trough alike), insensitive to the
    sampling noise of a probe that max - min picks up. A steeper wave's third harmonic raises
    crest to trough above it: compare with the target's own first harmonic (Fenton's at
    H / lambda = 0.059: 0.979 H)."""
    t = np.asarray(t, float)
    e = np.asarray(eta, float)
    w = (t >= start) & (t <= end) & np.isfinite(e)
    if np.count_nonzero(w) < 2 * harmonics + 2:
        return math.nan
    tw = t[w]
    om = 2 * math.pi / period
    cols = [np.ones_like(tw)]
    for n in range(1, harmonics + 1):
        cols += [np.cos(n * om * tw), np.sin(n * om * tw)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), e[w], rcond=None)
    return 2 * math.hypot(coef[1], coef[2])


def spectrum(t, eta, start: float, end: float, segment: float) -> tuple[np.ndarray, np.ndarray]:
    """The record's one-sided variance spectrum over [start, end] by Welch's method (Hann windows of
    ``segment`` seconds, half overlapping, the mean taken out): frequencies f (Hz) and S(f) (m^2/Hz),
    so that the integral of S over f is the record's variance. The record is resampled onto a
    uniform grid at its own mean sampling interval."""
    from scipy.signal import welch

    grid, e = _uniform(t, eta, start, end)
    dt = (grid[-1] - grid[0]) / (len(grid) - 1)
    n = min(len(grid), max(8, int(round(segment / dt))))
    f, S = welch(e - e.mean(), fs=1.0 / dt, window="hann", nperseg=n, noverlap=n // 2, detrend="constant")
    return f, S


def significant_height(f, S, band: tuple[float, float] | None = None) -> float:
    """H_m0 = 4 sqrt(m0) (m) of a spectrum S(f), m0 its integral over ``band`` (Hz; all of it when None)."""
    f = np.asarray(f, float)
    S = np.asarray(S, float)
    w = np.ones_like(f, bool) if band is None else (f >= band[0]) & (f <= band[1])
    integrate = getattr(np, "trapezoid", None) or np.trapz  # numpy < 2 names it trapz
    return 4.0 * math.sqrt(max(float(integrate(S[w], f[w])) if np.count_nonzero(w) > 1 else 0.0, 0.0))


def phase_profile(t, records, positions, period: float, start: float, end: float) -> dict:
    """The first harmonic along a line of probes: {"amplitude" (m), "phase" (rad, unwrapped),
    "wavenumber" (rad/m, the least-squares slope of -phase against x), "phase_speed" (m/s)}."""
    t = np.asarray(t, float)
    w = (t >= start) & (t <= end)
    om = 2 * math.pi / period
    tw = t[w]
    basis = np.column_stack([np.ones_like(tw), np.cos(om * tw), np.sin(om * tw)])
    amp, ph = [], []
    for e in records:
        c, *_ = np.linalg.lstsq(basis, np.asarray(e, float)[w], rcond=None)
        z = c[1] - 1j * c[2]  # e ~ Re(z exp(i om t))
        amp.append(abs(z))
        ph.append(np.angle(z))
    x = np.asarray(positions, float)
    order = np.argsort(x)
    phase = np.empty(len(x))
    phase[order] = np.unwrap(np.asarray(ph)[order])
    k = -np.polyfit(x, phase, 1)[0] if len(x) > 1 else math.nan
    return {"amplitude": np.asarray(amp), "phase": phase, "wavenumber": float(k), "phase_speed": om / k}


def _read_csv(path: str) -> dict:
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file")
    head = [h.strip() for h in rows[0]]
    cols = {h: [] for h in head}
    for r in rows[1:]:
        for h, v in zip(head, r):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(math.nan)
    return {h: np.array(v) for h, v in cols.items()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="greenwater waves", description="Wave record analysis.")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("reflection", help="incident and reflected waves from three probes (Mansard & Funke)")
    r.add_argument("csv", help="a CSV with a time column and one column per probe (greenwater's probes.csv)")
    r.add_argument("--probes", nargs=3, required=True, metavar="NAME", help="the three probes' column names")
    r.add_argument("--positions", nargs=3, type=float, required=True, metavar="X",
                   help="their positions along the wave's direction (m)")
    r.add_argument("--depth", type=float, required=True, help="water depth (m)")
    r.add_argument("--time", default="time", help="the time column's name [time]")
    r.add_argument("--start", type=float, help="start of the window (s) [the record's]")
    r.add_argument("--end", type=float, help="end of the window (s) [the record's]")
    r.add_argument("--period", type=float, help="the regular wave's period (s) [the spectrum's peak]")
    a = p.parse_args(argv)
    try:
        data = _read_csv(a.csv)
    except OSError as e:
        print(f"greenwater waves: cannot read {a.csv}: {e.strerror or e}", file=sys.stderr)
        return 2
    except ValueError as e:
        print(f"greenwater waves: {e}", file=sys.stderr)
        return 2
    missing = [c for c in (a.time, *a.probes) if c not in data]
    if missing:
        print(f"greenwater waves: {a.csv} has no column {', '.join(map(repr, missing))}; it has "
              f"{', '.join(data)}", file=sys.stderr)
        return 2
    if not a.depth > 0:
        print("greenwater waves: --depth must be > 0 m", file=sys.stderr)
        return 2
    try:
        out = reflection(data[a.time], [data[c] for c in a.probes], a.positions, a.depth, a.start, a.end, a.period)
    except ValueError as e:
        print(f"greenwater waves: {e}", file=sys.stderr)
        return 2
    print(f"reflection coefficient {out['reflection_coefficient']:.4f}")
    print(f"incident height {out['incident_height']:.4g} m, reflected height {out['reflected_height']:.4g} m, "
          f"peak period {out['peak_period']:.4g} s ({len(out['frequencies'])} frequencies fitted, "
          f"{out['left_out']} left out as singular)")
    return 0
