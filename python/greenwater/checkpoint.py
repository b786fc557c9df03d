"""Checkpoints: the whole state of a run in one file, written atomically, to continue it later.

``checkpoint_NNNNN.npz`` (NNNNN the step count) in the results folder holds

- ``solver``: the core solver's state, the bytes of ``FluidSolver.save_state()``: every
  per-point quantity the next step reads (positions, velocities, the accelerations and
  velocities of the previous steps that BDF2/BDFA and the jerk-corrected advection use, the
  pressure the quasi-compressible rows start from, PBD densities, free-surface flags), the time,
  the step count and the last step;
- ``meta``: JSON: the validated case, the probe and log series so far, and the run's own state
  (the next output and checkpoint times, the rows written to probes.csv and log.csv, the
  snapshots of the PVD).

A file is written under a temporary name and renamed into place, so a run killed while writing
leaves the previous checkpoint intact. A run continued from a checkpoint
(``greenwater run CASE --restart FILE``, :meth:`greenwater.Simulation.restart`) repeats the
uninterrupted run bit for bit with the same thread count, appending to its results folder.

The case may change on restart only in :data:`RESTART_FIELDS` (the end time, the output and
checkpoint intervals, the output folder, the probes); any other difference is refused, naming the
fields.
"""

from __future__ import annotations

import io
import json
import os
import zipfile

import numpy as np

FORMAT = 1

#: Case fields a restart may change (dotted paths; a path covers the fields below it).
RESTART_FIELDS = ("end_time", "description", "output.interval", "output.checkpoint_interval", "output.directory",
                  "output.probes_every_step", "probes", "probe_names", "probe_patches", "wave_probes", "wave_probe_names",
                  "patches.*.probes")


def file_name(steps: int) -> str:
    return f"checkpoint_{steps:05d}.npz"


def _flatten(x, prefix=""):
    if isinstance(x, dict):
        out = {}
        for k, v in x.items():
            out.update(_flatten(v, f"{prefix}.{k}" if prefix else str(k)))
        return out
    return {prefix: x}


def _allowed(path: str) -> bool:
    for a in RESTART_FIELDS:
        parts, got = a.split("."), path.split(".")
        if len(got) >= len(parts) and all(p in ("*", g) for p, g in zip(parts, got)):
            return True
    return False


def changed_fields(old: dict, new: dict) -> list[str]:
    """Dotted paths of the fields in which two validated cases differ, outside RESTART_FIELDS."""
    a, b = _flatten(old), _flatten(new)
    return sorted(k for k in set(a) | set(b) if not _allowed(k) and json.dumps(a.get(k)) != json.dumps(b.get(k)))


def write(path, solver_state: bytes, meta: dict) -> str:
    """Writes one checkpoint atomically (temporary file, then rename); returns its path."""
    path = os.fspath(path)
    folder, base = os.path.split(path)
    tmp = os.path.join(folder, f".{base}.tmp")
    buf = json.dumps({"format": FORMAT, **meta}, allow_nan=True).encode()
    try:
        with open(tmp, "wb") as f:
            np.savez(f, solver=np.frombuffer(solver_state, np.uint8), meta=np.frombuffer(buf, np.uint8))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


class CheckpointError(ValueError):
    """A checkpoint that cannot be read or does not fit the case."""


def read(path) -> tuple[bytes, dict]:
    """(solver state bytes, meta) of a checkpoint file; CheckpointError naming the file."""
    path = os.fspath(path)
    if not path.endswith(".npz") and not os.path.exists(path) and os.path.exists(path + ".npz"):
        path += ".npz"
    try:
        with np.load(path) as z:
            solver, meta = z["solver"].tobytes(), json.loads(z["meta"].tobytes().decode())
    except FileNotFoundError:
        raise CheckpointError(f"{path}: no such checkpoint") from None
    except (OSError, KeyError, ValueError, zipfile.BadZipFile, io.UnsupportedOperation) as e:
        raise CheckpointError(f"{path}: not a readable greenwater checkpoint ({e})") from None
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {meta.get('format')} (this version reads {FORMAT})")
    return solver, meta


def latest(directory) -> str | None:
    """The checkpoint of the most steps in a results folder, or None."""
    names = sorted(n for n in os.listdir(directory) if n.startswith("checkpoint_") and n.endswith(".npz"))
    return os.path.join(directory, names[-1]) if names else None
