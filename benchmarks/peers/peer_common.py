"""What every solver's child process shares: the run specification, the measures taken on the
fluid particles, and the files a child leaves for the driver.

A child is started as ``PYTHON child_<solver>.py SPEC.json`` by ``harness.py``, in its own
virtual environment, so this module needs nothing beyond NumPy and the standard library. The
specification (written by ``harness.case_spec``) names the case geometry, the spacing, the end
time, the sampling and the work folder. The child writes into that folder, flushing as it goes
so that a run cut off by the timeout or a crash keeps what it measured:

    meta.json      after set-up: particles, set-up wall time, solver parameters
    series.jsonl   one JSON object a line, one line per sample (front/height or sensor pressures)
    result.json    at the end: steps, loop wall time, mean dt, simulated time, peak memory, flags

Measures (the same code for every SPH solver, and for greenwater's points):

* surge front x_front = the largest x of any fluid particle; x_front_bulk = the front of the
  fluid that fills the bottom layer (``bulk_front``: the last bin along the floor at least half
  full, as interFoam's cells), which spray and films thinner than a particle do not move;
* residual height h = the largest y of the fluid particles with x < 0.05 a, or, when no particle
  is that close to the back wall, of those within 0.05 a of the smallest x (flagged);
* sensor pressure (SPH solvers) = a Shepard (kernel-weighted) average of the fluid particles'
  pressures within ``support`` of the sensor point, Wendland C2 weights; 0 (dry) when none is there;
* stability: any non-finite position, or any particle farther than one spacing outside the tank.
"""

from __future__ import annotations

import faulthandler
import json
import math
import os
import resource
import sys
import time
import traceback

import numpy as np

START = time.perf_counter()
faulthandler.enable()  # a segfaulting solver leaves the Python stack in the child's log


def load_spec(argv=None) -> dict:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        raise SystemExit("usage: child_<solver>.py SPEC.json")
    with open(argv[0], encoding="utf-8") as f:
        return json.load(f)


def peak_memory_mb() -> float:
    """This process's peak resident set size [MB] (Linux reports kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _plain(o):
    """NumPy scalars and arrays as plain JSON values."""
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def write_json(path, obj) -> None:
    tmp = f"{path}.tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(obj, f, allow_nan=True, default=_plain)
    os.replace(tmp, path)


def _clean(v):
    if isinstance(v, (np.floating, float)):
        return float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


class Recorder:
    """Samples a run and writes meta.json / series.jsonl / result.json into the work folder.

    The driver's loop wall time starts at the first sample after set-up (``start_loop``) so that
    set-up (geometry, volume maps, code generation) and the loop are timed apart.
    """

    def __init__(self, spec: dict):
        self.spec = spec
        self.work = spec["work_dir"]
        os.makedirs(self.work, exist_ok=True)
        self.case = spec["case"]
        self.a = spec.get("a", 1.0)
        self.spacing = spec["spacing"]
        self.tank = spec["tank"]  # [width, height], the tank spans [0, W] x [0, H]
        self.sample_dt = spec["sample_dt"]  # simulated seconds between samples
        self.end_time = spec["end_time"]
        self.sensors = np.asarray(spec.get("sensors", []), float).reshape(-1, 2)
        self.support = spec.get("sensor_support", 2.0) * self.spacing
        self._series = open(os.path.join(self.work, "series.jsonl"), "w", encoding="utf-8")
        self._next = 0.0
        self.loop_start = None
        self.loop_start_time = 0.0
        self.loop_start_steps = 0
        self.steps = 0
        self.particles = None
        self.nan = False
        self.left_tank = 0
        self.first_unstable_time = None
        self.last_time = 0.0
        self.height_fallbacks = 0

    # ---- set-up -----------------------------------------------------------------------------
    def setup_done(self, particles: int, parameters: dict | None = None, note: str | None = None):
        self.particles = int(particles)
        self.setup_wall = time.perf_counter() - START
        write_json(os.path.join(self.work, "meta.json"), {
            "particles": self.particles, "setup_wall_s": self.setup_wall,
            "parameters": parameters or {}, "note": note,
        })

    def start_loop(self, t: float, steps: int):
        self.loop_start = time.perf_counter()
        self.loop_start_time = float(t)
        self.loop_start_steps = int(steps)

    # ---- measures ---------------------------------------------------------------------------
    def check(self, x: np.ndarray, t: float) -> bool:
        """Flags non-finite positions and particles outside the tank; True when unstable."""
        finite = np.isfinite(x).all(axis=1)
        bad = not finite.all()
        m = self.spacing
        xf = x[finite]
        out = int(np.count_nonzero((xf[:, 0] < -m) | (xf[:, 0] > self.tank[0] + m)
                                   | (xf[:, 1] < -m) | (xf[:, 1] > self.tank[1] + m)))
        if bad:
            self.nan = True
        self.left_tank = max(self.left_tank, out)
        unstable = bad or out > 0
        if unstable and self.first_unstable_time is None:
            self.first_unstable_time = float(t)
        return unstable

    def front_and_height(self, x: np.ndarray):
        x = x[np.isfinite(x).all(axis=1)]
        if len(x) == 0:
            return math.nan, math.nan
        front = float(x[:, 0].max())
        strip = 0.05 * self.a
        near = x[:, 0] < strip
        if not near.any():  # nobody against the back wall: the nearest available strip
            self.height_fallbacks += 1
            near = x[:, 0] < x[:, 0].min() + strip
        return front, float(x[near, 1].max())

    def bulk_front(self, x: np.ndarray) -> float:
        """The front of the fluid that fills the bottom layer: the right edge of the last bin,
        2 spacings wide and 2 high along the floor, whose particles fill at least half of it
        (count x spacing^2 >= 1/2 of the bin), as interFoam's front is the last bottom cell with
        a fluid fraction above 1/2. Isolated particles ahead of the bulk (spray, a film thinner
        than a particle) do not move it; ``front_and_height``'s front counts them."""
        x = x[np.isfinite(x).all(axis=1)]
        d = self.spacing
        bottom = x[x[:, 1] < 2 * d, 0]
        if len(bottom) == 0:
            return math.nan
        bins = np.floor(bottom / (2 * d)).astype(np.int64)
        counts = np.bincount(bins - bins.min())
        full = np.flatnonzero(counts * d * d >= 0.5 * 4 * d * d)
        if len(full) == 0:
            return math.nan
        return float((full[-1] + bins.min() + 1) * 2 * d)

    def sensor_pressures(self, x: np.ndarray, p: np.ndarray) -> list:
        """Shepard average of p over the fluid particles within `support` of each sensor."""
        out = []
        for s in self.sensors:
            d = np.hypot(x[:, 0] - s[0], x[:, 1] - s[1])
            sel = d < self.support
            if not sel.any():
                out.append(0.0)  # no fluid at the sensor: gauge pressure zero (dry wall)
                continue
            q = d[sel] / self.support
            w = (1 - q) ** 4 * (1 + 4 * q)  # Wendland C2
            out.append(float(np.sum(w * p[sel]) / np.sum(w)))
        return out

    # ---- sampling ---------------------------------------------------------------------------
    def due(self, t: float) -> bool:
        return t >= self._next - 1e-12

    def sample(self, t: float, x: np.ndarray, p: np.ndarray | None = None, pressures=None,
               extra: dict | None = None) -> bool:
        """Records one sample at simulated time t from fluid positions x (N, >=2) and, for the
        pressure case, either the fluid particles' pressures p [Pa] (averaged at the sensors
        here) or ``pressures``, the solver's own probe values at the sensors. Returns True when
        the state is unstable."""
        x = np.asarray(x, float)[:, :2]
        unstable = self.check(x, t)
        row = {"t": float(t)}
        if self.case == "dam_break":
            front, height = self.front_and_height(x)
            row["x_front"] = front
            row["x_front_bulk"] = self.bulk_front(x)
            row["height"] = height
        elif pressures is not None:
            row["pressures"] = [float(v) for v in pressures]
        else:
            if p is None:
                row["pressures"] = None
            else:
                row["pressures"] = self.sensor_pressures(x[np.isfinite(x).all(axis=1)],
                                                         np.asarray(p, float)[np.isfinite(x).all(axis=1)])
        if unstable:
            row["unstable"] = True
        if extra:
            row.update({k: _clean(v) for k, v in extra.items()})
        self._series.write(json.dumps(row, default=_plain) + "\n")
        self._series.flush()
        while self._next <= t + 1e-12:
            self._next += self.sample_dt
        self.last_time = float(t)
        return unstable

    # ---- end --------------------------------------------------------------------------------
    def finish(self, t: float, steps: int, error: str | None = None, extra: dict | None = None):
        now = time.perf_counter()
        loop_start = self.loop_start if self.loop_start is not None else now
        loop_steps = int(steps) - self.loop_start_steps
        loop_time = float(t) - self.loop_start_time
        res = {
            "finished": error is None and t >= self.end_time - 1e-9,
            "error": error,
            "time_reached": float(t),
            "steps": int(steps),
            "loop_steps": loop_steps,
            "loop_simulated_s": loop_time,
            "loop_wall_s": now - loop_start,
            "mean_dt": float(t) / steps if steps else None,
            "peak_memory_self_mb": peak_memory_mb(),
            "nan": self.nan,
            "left_tank": self.left_tank,
            "first_unstable_time": self.first_unstable_time,
            "height_fallbacks": self.height_fallbacks,
            "threads_env": os.environ.get("OMP_NUM_THREADS"),
        }
        if extra:
            res.update(extra)
        self._series.close()
        write_json(os.path.join(self.work, "result.json"), res)


def error_text(e: BaseException) -> str:
    return "".join(traceback.format_exception(type(e), e, e.__traceback__))[-3000:]
