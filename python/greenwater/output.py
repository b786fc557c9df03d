"""The results folder of a simulation: VTU snapshots with a PVD index, probe and log tables, summary.

Layout (``NAME`` is the case's ``name``, thesis appendix J; snapshots as in appendix K: one
vertex cell per point, so ParaView can triangulate the cloud with its Delaunay filter)::

    NAME_00000.vtu ...   one point cloud per snapshot, 2D data padded to 3 components
    NAME.pvd             VTK collection of the snapshots with their times (open this in ParaView)
    probes.csv           time, pressure probes p0..., NAME.p0... (fixed to patch NAME), wave-probe elevations w0...
    body_NAME.csv        per step: a moving body's centre, orientation, velocities, the fluid's force and moment
    log.csv              one row of step statistics per call
    events.csv           impact events of every probe and body force component (greenwater.statistics)
    summary.json         end-of-run figures

Files stay valid if the run stops between two calls: every snapshot and the index are written to
a temporary file and renamed into place, and each table row is flushed as it is written.
"""

from __future__ import annotations

import csv
import json
import os
from xml.sax.saxutils import quoteattr

import numpy as np

__all__ = ["ResultWriter", "read_log", "read_probes"]


def _temporary(path):
    """A hidden temporary name next to ``path`` (same folder, so ``os.replace`` is atomic)."""
    folder, base = os.path.split(path)
    return os.path.join(folder, f".{base}.tmp")


def _atomic_write(path, write):
    """Calls ``write(file)`` on a temporary file next to ``path``, then renames it onto ``path``."""
    tmp = _temporary(path)
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            write(f)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


_EMPTY_VTU = """<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="0" NumberOfCells="0">
      <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii"></DataArray></Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii"></DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii"></DataArray>
        <DataArray type="UInt8" Name="types" format="ascii"></DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
"""


def _json_default(x):
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    raise TypeError(f"summary: cannot write a {type(x).__name__} to JSON")


def _cell(x):
    """A table cell: floats in full precision (repr round-trips), None as an empty cell."""
    if x is None:
        return ""
    if isinstance(x, (float, np.floating)):
        return repr(float(x))
    if isinstance(x, np.generic):
        return str(x.item())
    return str(x)


class _Table:
    """A CSV file whose header comes from the first row and whose rows are flushed one by one."""

    def __init__(self, path):
        self.path = path
        self.columns = None
        self._file = None
        self.rows = 0

    def resume(self, rows: int, columns=None):
        """Continues the table after its first ``rows`` rows (those after them are dropped): a
        restarted run appends where its checkpoint was taken. ``columns``: the new header, the
        kept rows' cells moved under it (empty for a new column)."""
        if not os.path.exists(self.path):
            if rows:
                raise ValueError(f"{self.path}: missing; the checkpoint expects {rows} rows in it")
            return
        with open(self.path, encoding="utf-8", newline="") as f:
            table = list(csv.reader(f))
        if len(table) < rows + 1:
            raise ValueError(f"{self.path}: {max(len(table) - 1, 0)} rows, fewer than the {rows} the checkpoint expects")
        header, body = table[0], table[1 : rows + 1]
        if columns is not None and list(columns) != header:
            body = [[r[header.index(c)] if c in header else "" for c in columns] for r in body]
            header = list(columns)
        tmp = _temporary(self.path)
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(body)
        os.replace(tmp, self.path)
        self.columns = header
        self._file = open(self.path, "a", encoding="utf-8", newline="")
        self._writer = csv.writer(self._file)
        self.rows = rows

    def write(self, values: dict):
        if self._file is None:
            self.columns = list(values)
            self._file = open(self.path, "w", encoding="utf-8", newline="")
            self._writer = csv.writer(self._file)
            self._writer.writerow(self.columns)
        extra = [k for k in values if k not in self.columns]
        if extra:
            raise ValueError(f"{os.path.basename(self.path)}: columns {extra} are not in the header {self.columns} "
                             "(the first row fixes the columns)")
        self._writer.writerow([_cell(values.get(k)) for k in self.columns])
        self._file.flush()
        self.rows += 1

    def close(self):
        if self._file is not None:
            self._file.close()
            self._file = None


class ResultWriter:
    """Writes one simulation's results into ``directory`` (created with its parents)."""

    def __init__(self, directory, name, dimensions, probe_names=(), wave_probe_names=()):
        if dimensions not in (2, 3):
            raise ValueError(f"dimensions must be 2 or 3, got {dimensions!r}")
        self.directory = os.fspath(directory)
        self.name = name
        self.dimensions = dimensions
        self.probe_names = list(probe_names)
        self.wave_probe_names = list(wave_probe_names)
        self.snapshots: list[tuple[float, str]] = []  # (time, file name)
        os.makedirs(self.directory, exist_ok=True)
        self._probes = _Table(os.path.join(self.directory, "probes.csv"))
        self._log = _Table(os.path.join(self.directory, "log.csv"))
        self._bodies: dict[str, _Table] = {}

    def state(self) -> dict:
        """What a checkpoint keeps of the writer: the rows of each table and the snapshots."""
        return {"probe_rows": self._probes.rows, "log_rows": self._log.rows, "snapshots": list(self.snapshots),
                "body_rows": {k: t.rows for k, t in self._bodies.items()}}

    def resume(self, state: dict):
        """Continues the results of a checkpoint (``state()``): the tables keep their first rows,
        the PVD its snapshots; later rows, snapshots and their VTU files are dropped."""
        self._probes.resume(state["probe_rows"], ["time", *self.probe_names, *self.wave_probe_names])
        self._log.resume(state["log_rows"])
        for name, rows in state.get("body_rows", {}).items():
            self._body_table(name).resume(rows)
        self.snapshots = [(float(t), f) for t, f in state["snapshots"]]
        kept = {f for _, f in self.snapshots}
        for f in os.listdir(self.directory):
            if f.startswith(f"{self.name}_") and f.endswith(".vtu") and f not in kept:
                os.unlink(self.path(f))
        _atomic_write(self.path(f"{self.name}.pvd"), self._write_pvd)

    def path(self, file_name):
        return os.path.join(self.directory, file_name)

    # ---- snapshots ------------------------------------------------------------------------------
    def _padded(self, key, a, n):
        a = np.asarray(a)
        if a.dtype == bool:
            a = a.astype(np.uint8)  # VTK has no boolean arrays
        if a.ndim == 2 and a.shape[1] == self.dimensions and self.dimensions == 2:
            a = np.concatenate([a, np.zeros((n, 1), a.dtype)], axis=1)
        if a.shape[:1] != (n,) or a.ndim > 2 or (a.ndim == 2 and a.shape[1] != 3):
            raise ValueError(f"{key}: expected shape ({n},) or ({n}, {self.dimensions}), got {a.shape}")
        return np.ascontiguousarray(a)

    def snapshot(self, time, points, point_data=None) -> str:
        """Writes ``NAME_NNNNN.vtu`` (points (N, d), arrays (N,) or (N, d)), updates the PVD; returns the path."""
        import meshio

        points = np.asarray(points)
        if points.ndim != 2 or points.shape[1] != self.dimensions:
            raise ValueError(f"points: expected shape (N, {self.dimensions}), got {points.shape}")
        n = len(points)
        data = {k: self._padded(k, v, n) for k, v in (point_data or {}).items()}
        xyz = self._padded("points", points, n)
        cells = [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))]
        file_name = f"{self.name}_{len(self.snapshots):05d}.vtu"
        path = self.path(file_name)
        tmp = _temporary(path)
        try:
            if n:
                meshio.write(tmp, meshio.Mesh(xyz, cells, point_data=data), file_format="vtu")
            else:  # meshio's binary writer produces no readable data blocks for an empty cloud
                with open(tmp, "w", encoding="utf-8") as f:
                    f.write(_EMPTY_VTU)
            os.replace(tmp, path)
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)
        self.snapshots.append((float(time), file_name))
        _atomic_write(self.path(f"{self.name}.pvd"), self._write_pvd)
        return path

    def _write_pvd(self, f):
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
                "  <Collection>\n")
        for time, file_name in self.snapshots:
            f.write(f'    <DataSet timestep="{time!r}" group="" part="0" file={quoteattr(file_name)}/>\n')
        f.write("  </Collection>\n</VTKFile>\n")

    # ---- tables ---------------------------------------------------------------------------------
    def probes(self, time, pressures=(), elevations=()):
        """Appends one row to probes.csv: time, then each pressure probe, then each wave probe."""
        pressures, elevations = np.ravel(pressures), np.ravel(elevations)
        if len(pressures) != len(self.probe_names) or len(elevations) != len(self.wave_probe_names):
            raise ValueError(f"probes: expected {len(self.probe_names)} pressures and {len(self.wave_probe_names)} "
                             f"elevations, got {len(pressures)} and {len(elevations)}")
        row = {"time": float(time)}
        row.update(zip(self.probe_names, map(float, pressures)))
        row.update(zip(self.wave_probe_names, map(float, elevations)))
        self._probes.write(row)

    def _body_table(self, name) -> _Table:
        if name not in self._bodies:
            self._bodies[name] = _Table(os.path.join(self.directory, f"body_{name}.csv"))
        return self._bodies[name]

    def body(self, name: str, columns, values):
        """Appends one row to body_NAME.csv (greenwater.bodies.BODY_COLUMNS)."""
        if len(columns) != len(values):
            raise ValueError(f"body {name}: {len(values)} values for the {len(columns)} columns {list(columns)}")
        self._body_table(name).write(dict(zip(columns, map(float, values))))

    def events(self, rows):
        """Writes events.csv, one impact event a row (greenwater.statistics.EVENT_COLUMNS)."""
        from greenwater.statistics import EVENT_COLUMNS

        def write(f):
            w = csv.writer(f)
            w.writerow(EVENT_COLUMNS)
            for r in rows:
                w.writerow([r[c] if c == "series" else _cell(float(r[c])) for c in EVENT_COLUMNS])

        _atomic_write(self.path("events.csv"), write)

    def log(self, row: dict):
        """Appends ``row`` to log.csv; the first row's keys are the columns, later ones may leave some out."""
        self._log.write(row)

    def summary(self, data: dict):
        """Writes summary.json (numpy scalars and arrays become numbers and lists)."""
        _atomic_write(self.path("summary.json"),
                      lambda f: f.write(json.dumps(data, indent=2, default=_json_default) + "\n"))

    def close(self):
        self._probes.close()
        self._log.close()
        for t in self._bodies.values():
            t.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _read_table(path) -> dict:
    """Columns of a CSV file written by :class:`ResultWriter`: floats (empty cells NaN), else strings."""
    with open(path, encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    out = {}
    for j, key in enumerate(header):
        cells = [r[j] if j < len(r) else "" for r in body]
        try:
            out[key] = np.array([float(c) if c else np.nan for c in cells], dtype=np.float64)
        except ValueError:
            out[key] = np.array(cells, dtype=str)
    return out


def read_probes(path) -> dict[str, np.ndarray]:
    """probes.csv as {column: array}: ``time``, ``p0``..., ``w0``..."""
    return _read_table(path)


def read_log(path) -> dict[str, np.ndarray]:
    """log.csv as {column: array}; numeric columns as floats (missing cells NaN), others as strings."""
    return _read_table(path)
