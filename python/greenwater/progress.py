"""A progress bar for a simulation running to its end time (``end_time`` of the case file, thesis appendix J).

    [########............]  40%  t=0.400/1.000 s  212 steps  35.1 steps/s  0.066 sim s/s  ETA 0:00:09  it=23

``sim s/s`` is simulated seconds per wall-clock second. On a terminal the line is redrawn in
place; in a log file (any stream that is not a TTY) a full line is printed at each tenth of the
run, so logs stay short.
"""

from __future__ import annotations

import math
import sys
import time as _time

__all__ = ["ProgressBar"]


def _clock(seconds):
    if not math.isfinite(seconds):
        return "-:--:--"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class ProgressBar:
    """Reports simulated time against ``end_time``, step rate, simulated seconds per wall second and ETA."""

    width = 20

    def __init__(self, end_time, stream=None, enabled=True, min_interval=0.2, start_time=0.0):
        if not end_time > start_time:
            raise ValueError(f"end_time must be > start_time ({start_time}), got {end_time}")
        self.end_time, self.start_time = float(end_time), float(start_time)
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.min_interval = min_interval
        isatty = getattr(self.stream, "isatty", None)
        self.tty = bool(isatty and isatty())
        self._started = _time.monotonic()
        self._drawn_at = -math.inf   # wall clock of the last redraw (TTY)
        self._tenth = -1             # last tenth of the run printed (not a TTY)
        self._last = None            # latest line, and whether it has been shown
        self._shown = True
        self._width = 0
        self._digits = max(0, 3 - math.floor(math.log10(self.end_time - self.start_time)))

    def fraction(self, time):
        return min(max((time - self.start_time) / (self.end_time - self.start_time), 0.0), 1.0)

    def line(self, time, steps, extra=""):
        """The progress line for simulated ``time`` after ``steps`` steps."""
        frac = self.fraction(time)
        wall = _time.monotonic() - self._started
        filled = int(frac * self.width)
        sim_rate = (time - self.start_time) / wall if wall > 0 else 0.0
        eta = (self.end_time - time) / sim_rate if sim_rate > 0 else math.inf
        d = self._digits
        parts = [
            f"[{'#' * filled}{'.' * (self.width - filled)}]",
            f"{math.floor(frac * 100):3d}%",
            f"t={time:.{d}f}/{self.end_time:.{d}f} s",
            f"{steps} steps",
            f"{steps / wall if wall > 0 else 0.0:.1f} steps/s",
            f"{sim_rate:.3g} sim s/s",
            f"ETA {_clock(max(eta, 0.0))}",
        ]
        return "  ".join(parts + ([extra] if extra else []))

    def update(self, time, steps, extra: str = ""):
        if not self.enabled:
            return
        text = self.line(time, steps, extra)
        self._last, self._shown = text, False
        if self.tty:
            now = _time.monotonic()
            if now - self._drawn_at >= self.min_interval or time >= self.end_time:
                self._drawn_at = now
                self._draw(text)
        else:
            tenth = math.floor(self.fraction(time) * 10)
            if tenth > self._tenth:
                self._tenth = tenth
                self._draw(text)

    def _draw(self, text):
        if self.tty:
            self.stream.write("\r" + text.ljust(self._width))
            self._width = len(text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
        self._shown = True

    def close(self):
        """Shows the latest state if it was not shown, and ends the line on a terminal."""
        if not self.enabled or self._last is None:
            return
        if not self._shown:
            self._draw(self._last)
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
        self._last = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
