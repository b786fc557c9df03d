"""Load statistics of probe and body-force series: the pressure impulse per period of a periodic
motion (the measure of thesis tables 5.2 and 5.3) and impact events.

Impulse per period: over every whole period [start + k T, start + (k + 1) T] that the series
covers, I_k = the integral of p dt (trapezoidal, signed: the tensile pressures of a swaying tank
count); reported as their mean, standard deviation and count.

Impact event (``events``): a maximal interval in which the signal exceeds ``threshold`` (default:
``EVENT_FRACTION`` of the series' largest value after ``start``); intervals closer than
``merge_gap`` are one event. Per event: start (first sample above), peak time, peak, rise time
(peak time - start), duration (last sample above - start) and impulse (the integral of the signal
from the last sample below the threshold before the event to the first one after it). tests/python/test_statistics.py checks this definition on signals made to measure.
"""

from __future__ import annotations

import numpy as np

__all__ = ["impulse_per_period", "events", "EVENT_FRACTION", "EVENT_COLUMNS"]

EVENT_FRACTION = 0.2
EVENT_COLUMNS = ["series", "start", "peak_time", "peak", "rise_time", "duration", "impulse"]


def _integral(t, p, a, b):
    """The integral of the linear interpolant of (t, p) over [a, b]."""
    inside = (t > a) & (t < b)
    tt = np.concatenate([[a], t[inside], [b]])
    pp = np.interp(tt, t, p)
    return float(np.sum(0.5 * (pp[1:] + pp[:-1]) * np.diff(tt)))


def impulse_per_period(t, p, period: float, start: float = 0.0) -> dict:
    """{"mean", "std", "periods", "impulses"} of the integral of p over each whole period after
    ``start``; periods = 0 (mean None) when the series covers none."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    ok = np.isfinite(t) & np.isfinite(p)
    t, p = t[ok], p[ok]
    if period <= 0 or len(t) < 2:
        return {"mean": None, "std": None, "periods": 0, "impulses": []}
    first = max(start, float(t[0]))
    k0 = int(np.ceil((first - start) / period - 1e-9))
    out = []
    k = k0
    while start + (k + 1) * period <= t[-1] + 1e-9:
        out.append(_integral(t, p, start + k * period, start + (k + 1) * period))
        k += 1
    if not out:
        return {"mean": None, "std": None, "periods": 0, "impulses": []}
    return {"mean": float(np.mean(out)), "std": float(np.std(out)), "periods": len(out), "impulses": out}


def events(t, p, threshold: float | None = None, start: float = 0.0, merge_gap: float = 0.0, name: str = "") -> list:
    """Impact events of one series (module docstring), as dicts with EVENT_COLUMNS."""
    t, p = np.asarray(t, float), np.asarray(p, float)
    ok = np.isfinite(t) & np.isfinite(p) & (t >= start)
    t, p = t[ok], p[ok]
    if len(t) < 2:
        return []
    if threshold is None:
        peak = float(np.max(p))
        if not peak > 0:
            return []
        threshold = EVENT_FRACTION * peak
    above = p > threshold
    spans = []
    i = 0
    while i < len(t):
        if not above[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(t) and above[j + 1]:
            j += 1
        if spans and t[i] - t[spans[-1][1]] <= merge_gap:
            spans[-1][1] = j
        else:
            spans.append([i, j])
        i = j + 1
    out = []
    for i, j in spans:
        k = i + int(np.argmax(p[i : j + 1]))
        lo = t[i - 1] if i > 0 else t[i]
        hi = t[j + 1] if j + 1 < len(t) else t[j]
        out.append({"series": name, "start": float(t[i]), "peak_time": float(t[k]), "peak": float(p[k]),
                    "rise_time": float(t[k] - t[i]), "duration": float(t[j] - t[i]),
                    "impulse": _integral(t, p, lo, hi)})
    return out
