"""Readers for the published reference data in ``shared/reference/`` (thesis chapter 5).

Each CSV there starts with ``#`` lines naming the original paper, where the numbers were
taken from, units, non-dimensionalisation and caveats, then one header line and
comma-separated numbers. The readers below return NumPy arrays sorted by the abscissa (a
stable sort: some digitised curves are not in time order and contain vertical segments,
whose points keep their order in the file), in the units stated by each docstring.

The folder is found by :func:`reference_dir`: the environment variable
``GREENWATER_REFERENCE_DIR``, else ``<repository root>/../shared/reference``, else the copy the
repository carries, ``<repository root>/cases/reference_data`` (a clone on its own).

Datasets:

* Martin & Moyce (1952), Phil. Trans. R. Soc. A 244:312-324 -- 2D dam break, column
  height/width n^2 = 2, width a = 2.25 in: surge front (Table 2 and the Fig. 3 curve) and
  residual column height (Table 6).
* Koshizuka & Oka (1996), Nucl. Sci. Eng. 123:421-434 -- 2D dam break, a = 0.146 m,
  height 2a: surge front.
* Lobovsky, Botia-Vera, Castellana, Mas-Soler & Souto-Iglesias (2014), J. Fluids Struct.
  48:407-434 -- dam break H = 300 mm (thesis §5.4.2): wall pressures.
* Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387-411 -- lid-driven cavity centreline
  velocities (thesis §5.2).
"""

from __future__ import annotations

import functools
import io
import math
import os
from pathlib import Path

import numpy as np

__all__ = [
    "reference_dir",
    "read_csv",
    "file_comments",
    "MARTIN_MOYCE_A_M",
    "KOSHIZUKA_OKA_A_M",
    "LOBOVSKY_H300",
    "LOBOVSKY_SENSORS",
    "martin_moyce_surge_front",
    "martin_moyce_surge_front_digitised",
    "martin_moyce_residual_height",
    "koshizuka_oka_surge_front",
    "lobovsky_pressure",
    "lobovsky_sensor2_band",
    "lobovsky_sensor1_digitised",
    "ghia_u_vertical",
    "ghia_v_horizontal",
]

ENV_VAR = "GREENWATER_REFERENCE_DIR"

#: Martin & Moyce (1952): initial column width a = 2.25 in, in metres (height n^2 a = 4.5 in).
MARTIN_MOYCE_A_M = 2.25 * 0.0254
#: Koshizuka & Oka (1996): initial column width L = a = 0.146 m (height 2a = 0.292 m).
KOSHIZUKA_OKA_A_M = 0.146

#: Lobovsky et al. (2014) dam break with filling height H = 300 mm (thesis §5.4.2, figure 5.32).
#: Dimensions from the thesis and the reference files' comments; x runs from the upstream
#: wall along the tank, z up from the bed, the pressure sensors sit on the downstream wall
#: (x = tank_length_m). ``pressure_scale_Pa`` and ``time_scale_s`` are the scales the
#: reference files were made non-dimensional with (rho g H with rho = 1000 kg/m^3,
#: g = 9.81 m/s^2, and sqrt(H/g)); the thesis gives the water as 997 kg/m^3.
LOBOVSKY_H300 = {
    "tank_length_m": 1.610,
    "tank_height_m": 0.600,
    "tank_width_m": 0.150,
    "tank_wall_thickness_m": 0.020,
    "column_length_m": 0.600,
    "column_height_m": 0.300,
    "gate_to_downstream_wall_m": 1.010,
    "gate_lift_speed_median_m_per_s": 3.46,
    "water_density_kg_per_m3": 997.0,
    "water_kinematic_viscosity_m2_per_s": 8.9e-7,
    "sensor1_height_m": 0.003,
    "sensor2_height_m": 0.015,
    "sensor2L_height_m": 0.015,
    "sensor3_height_m": 0.030,
    "sensor4_height_m": 0.080,
    "sensor1_diameter_m": 0.0042,
    "sensor_wall_x_m": 1.610,
    "gravity_m_per_s2": 9.81,
    "nondim_density_kg_per_m3": 1000.0,
    "pressure_scale_Pa": 1000.0 * 9.81 * 0.300,
    "time_scale_s": math.sqrt(0.300 / 9.81),
}

#: Sensors in the single-event record, mapped to their column and height above the bed [m].
#: "2L" is the laterally offset twin of sensor 2 (same height).
LOBOVSKY_SENSORS = {
    "1": ("p_sensor1", 0.003),
    "2": ("p_sensor2", 0.015),
    "2L": ("p_sensor2L", 0.015),
    "3": ("p_sensor3", 0.030),
    "4": ("p_sensor4", 0.080),
}

_FILES = {
    "mm_table2": "martin_moyce1952_table2_surge_front_n2_2_a2.25in.csv",
    "mm_fig3": "martin_moyce1952_surge_front_n2_2_a2.25in.csv",
    "mm_table6": "martin_moyce1952_table6_residual_height_n2_2_a2.25in.csv",
    "ko": "koshizuka_oka1996_surge_front_exp.csv",
    "lob_event": "lobovsky2014_H300_pressure_single_event_20kHz.csv",
    "lob_band2": "lobovsky2014_H300_sensor2_pressure_median_p2.5_p97.5.csv",
    "lob_dig1": "lobovsky2014_H300_sensor1_pressure_pysph_digitised.csv",
    "ghia_u": "ghia1982_u_vertical_centreline.csv",
    "ghia_v": "ghia1982_v_horizontal_centreline.csv",
}


# ----------------------------------------------------------------------------- locating files


def _repo_root(start: Path) -> Path | None:
    """The nearest folder at or above ``start`` holding ``pyproject.toml``, or None."""
    start = start.resolve()
    for folder in (start, *start.parents):
        if (folder / "pyproject.toml").is_file():
            return folder
    return None


def reference_dir() -> Path:
    """The folder of reference CSVs.

    In order of preference: the folder named by the environment variable
    ``GREENWATER_REFERENCE_DIR``; ``<repo root>/../shared/reference`` where the repository
    root is the nearest folder holding ``pyproject.toml`` above the current working
    directory, then the repository's own copy ``<repo root>/cases/reference_data``; the same
    above this module's file. The first that is an existing directory
    wins.

    Raises:
        FileNotFoundError: none of these exists; the message lists every place looked at.
    """
    looked: list[str] = []
    env = os.environ.get(ENV_VAR)
    if env:
        p = Path(env).expanduser()
        if p.is_dir():
            return p.resolve()
        looked.append(f"${ENV_VAR} = {p} (not a directory)")
    else:
        looked.append(f"${ENV_VAR} (not set)")
    seen: set[Path] = set()
    for label, start in (("current directory", Path.cwd()), ("module file", Path(__file__).parent)):
        root = _repo_root(start)
        if root is None:
            looked.append(f"no pyproject.toml above the {label} {start}")
            continue
        # the shared folder beside the repository, else the copy the repository carries
        for candidate in ((root.parent / "shared" / "reference").resolve(), (root / "cases" / "reference_data").resolve()):
            if candidate in seen:
                continue
            seen.add(candidate)
            if candidate.is_dir():
                return candidate
            looked.append(f"{candidate} (repository root {root} found from the {label}; missing)")
    raise FileNotFoundError(
        "greenwater reference data not found; looked at: " + "; ".join(looked)
        + f". Set {ENV_VAR} to the folder holding the reference CSVs (shared/reference)."
    )


@functools.lru_cache(maxsize=32)
def _parse(path: str) -> tuple[tuple[str, ...], tuple[str, ...], np.ndarray]:
    comments: list[str] = []
    header: list[str] | None = None
    body: list[str] = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                comments.append(s.lstrip("#").strip())
            elif header is None:
                header = [h.strip() for h in s.split(",")]
            else:
                body.append(s)
    if header is None or not body:
        raise ValueError(f"{path}: no header line or no data rows after the '#' comments")
    data = np.loadtxt(io.StringIO("\n".join(body)), delimiter=",", ndmin=2)
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: header has {len(header)} columns {header}, data rows have {data.shape[1]}")
    data.setflags(write=False)
    return tuple(header), tuple(comments), data


def _path(filename: str) -> Path:
    p = reference_dir() / filename
    if not p.is_file():
        raise FileNotFoundError(f"reference file {filename!r} not found in {p.parent}")
    return p


def read_csv(filename: str) -> dict[str, np.ndarray]:
    """All numeric columns of one reference CSV (a file name inside :func:`reference_dir`),
    as a dict from header name to a float array, in file order (not sorted)."""
    header, _, data = _parse(str(_path(filename)))
    return {name: data[:, k].copy() for k, name in enumerate(header)}


def file_comments(filename: str) -> list[str]:
    """The ``#`` comment lines of one reference CSV (source, units, caveats), ``#`` stripped."""
    return list(_parse(str(_path(filename)))[1])


def _column(cols: dict[str, np.ndarray], filename: str, *candidates: str) -> np.ndarray:
    """The first of ``candidates`` present in ``cols``, case-insensitively."""
    lower = {k.lower(): k for k in cols}
    for c in candidates:
        if c.lower() in lower:
            return cols[lower[c.lower()]]
    raise KeyError(f"{filename}: none of the columns {candidates} found (columns: {list(cols)})")


def _sorted(x: np.ndarray, *ys: np.ndarray) -> tuple[np.ndarray, ...]:
    order = np.argsort(x, kind="stable")
    return (x[order], *(y[order] for y in ys))


def _xy(key: str, xnames: tuple[str, ...], ynames: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    name = _FILES[key]
    cols = read_csv(name)
    return _sorted(_column(cols, name, *xnames), _column(cols, name, *ynames))


# ----------------------------------------------------------------------------- dam break kinematics


def martin_moyce_surge_front() -> tuple[np.ndarray, np.ndarray]:
    """Martin & Moyce (1952) Phil. Trans. R. Soc. A 244:312-324, Table 2: surge-front
    position of a collapsing 2D column, height/width n^2 = 2, width a = 2.25 in.

    Returns:
        (T, Z): T = t sqrt(2 g / a) (= n t sqrt(g/a)), Z = x / a with x the front's distance
        from the back wall; both non-dimensional, sorted by T. Z starts at 1.11 (T = 0.41)
        and reaches 4.11 at T = 3.33.
    """
    return _xy("mm_table2", ("T",), ("Z",))


def martin_moyce_surge_front_digitised() -> tuple[np.ndarray, np.ndarray]:
    """Martin & Moyce (1952) Phil. Trans. R. Soc. A 244:312-324, Fig. 3 curve (n^2 = 2,
    a = 2.25 in) as digitised by the PySPH developers; extends to T = 9.2.

    Returns:
        (T, Z): T = t sqrt(2 g / a), Z = x / a, non-dimensional, sorted by T.
    """
    return _xy("mm_fig3", ("T",), ("Z",))


def martin_moyce_residual_height() -> tuple[np.ndarray, np.ndarray]:
    """Martin & Moyce (1952) Phil. Trans. R. Soc. A 244:312-324, Table 6: residual height
    of the column at the back wall, n^2 = 2, a = 2.25 in (initial height 4.5 in).

    Returns:
        (tau, H): tau = t sqrt(g / a) -- NOT multiplied by n, unlike the surge-front T; use
        T = sqrt(2) tau to plot both on one axis -- and H = h / (n^2 a), the residual height
        over the initial height; non-dimensional, sorted by tau. H falls from 0.94
        (tau = 0.56) to 0.11 (tau = 5.25).
    """
    return _xy("mm_table6", ("tau", "T"), ("H",))


def koshizuka_oka_surge_front() -> tuple[np.ndarray, np.ndarray]:
    """Koshizuka & Oka (1996) Nucl. Sci. Eng. 123:421-434: dam-break experiment, column
    width a = L = 0.146 m and height 2a (n^2 = 2), surge front digitised by the PySPH
    developers.

    The file already stores the Martin & Moyce variables, so no conversion is made.

    Returns:
        (T, Z): T = t sqrt(2 g / a), Z = x / a (front distance from the wall over the initial
        column width), non-dimensional, sorted by T; from (0, 1) to (3.10, 3.62).
    """
    return _xy("ko", ("T",), ("Z",))


# ----------------------------------------------------------------------------- Lobovsky et al. 2014


def _lob_scales(rho: float | None) -> tuple[float, float]:
    """(time scale [s], pressure scale [Pa]) of the Lobovsky files' non-dimensionalisation."""
    g = LOBOVSKY_H300["gravity_m_per_s2"]
    H = LOBOVSKY_H300["column_height_m"]
    rho = LOBOVSKY_H300["nondim_density_kg_per_m3"] if rho is None else float(rho)
    return math.sqrt(H / g), rho * g * H


_LOB_UNITS_DOC = """
    The reference files store T = t sqrt(g/H) and P = p / (rho g H) with H = 0.3 m,
    g = 9.81 m/s^2 and rho = 1000 kg/m^3 (the conversion the files state: P x 2943 Pa); the
    reader converts to t = T sqrt(H/g) [s] (time scale 0.1749 s) and p = P rho g H [Pa].
    Pass ``rho`` to rescale with another density (e.g. 997, the water of the experiment,
    0.3 % lower), or ``nondimensional=True`` to get (T, P) as stored.

    Time origin: that of the source record, not shifted here (first sample at one sampling
    step, T = 2.86e-4). The pressure files do not state the origin; the wave-tip file of the
    same experiment (lobovsky2014_H300_wave_tip_position.csv) measures t from the gate's
    first motion, and the pressure record is consistent with that origin: the tip reaches
    x = 3.08 H at T = 2.42, just short of the wall at 3.37 H, and sensor 1 starts rising at
    T = 2.445. A simulation that releases the column at t = 0 without a gate reaches the
    wall somewhat earlier: align impact times explicitly (``compare.plot_lobovsky_pressure``
    takes a ``time_shift``).
"""


def lobovsky_pressure(
    sensor=1, *, nondimensional: bool = False, rho: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Lobovsky et al. (2014) J. Fluids Struct. 48:407-434, dam break H = 300 mm: raw
    pressure record of ONE realisation ("peak event 5", 20 kHz) at a sensor on the downstream
    wall (via TNL-SPH). Not an ensemble statistic: see :func:`lobovsky_sensor2_band`.

    Args:
        sensor: 1 (z = 3 mm), 2 (z = 15 mm), "2L" (lateral twin of 2), 3 (z = 30 mm) or
            4 (z = 80 mm); see ``LOBOVSKY_SENSORS``.
    {units}
    Returns:
        (t, p): time [s] from 5.0e-5 s in steps of 5.0e-5 s (20 kHz) to 1.25 s, gauge
        pressure [Pa]. Sensor 1 peaks at 8.95 kPa at t = 0.429 s (T = 2.455).
    """
    key = str(sensor).upper()
    if key not in LOBOVSKY_SENSORS:
        raise ValueError(f"Lobovsky sensor must be one of {list(LOBOVSKY_SENSORS)} (got {sensor!r})")
    name = _FILES["lob_event"]
    cols = read_csv(name)
    T, P = _sorted(_column(cols, name, "T"), _column(cols, name, LOBOVSKY_SENSORS[key][0]))
    if nondimensional:
        return T, P
    ts, ps = _lob_scales(rho)
    return T * ts, P * ps


def lobovsky_sensor2_band(
    *, nondimensional: bool = False, rho: float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Lobovsky et al. (2014) J. Fluids Struct. 48:407-434, dam break H = 300 mm, sensor 2
    (downstream wall, z = 15 mm): pointwise median and 2.5 % / 97.5 % percentiles over the
    ~100 repetitions (via AQUAgpusph). No such band exists in the files for sensor 1.
    {units}
    Returns:
        (t, median, p2_5, p97_5): time [s] (20 kHz, to 1.25 s) and the three pressure series
        [Pa], with p2_5 <= median <= p97_5. The median peaks at about 5.5 kPa (P = 1.87) at
        t = 0.455 s (T = 2.60).
    """
    name = _FILES["lob_band2"]
    cols = read_csv(name)
    T, med, lo, hi = _sorted(
        _column(cols, name, "T"),
        _column(cols, name, "p_median", "median"),
        _column(cols, name, "p_p2.5", "p2.5", "p_2.5"),
        _column(cols, name, "p_p97.5", "p97.5", "p_97.5"),
    )
    if nondimensional:
        return T, med, lo, hi
    ts, ps = _lob_scales(rho)
    return T * ts, med * ps, lo * ps, hi * ps


def lobovsky_sensor1_digitised(
    *, nondimensional: bool = False, rho: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Lobovsky et al. (2014) J. Fluids Struct. 48:407-434, dam break H = 300 mm, sensor 1
    (z = 3 mm): one curve digitised from a figure by the PySPH developers (61 points; peak
    P = 2.84 at T = 2.45, probably the same single event as :func:`lobovsky_pressure`).
    Several points share T at the impact (a vertical rise); they keep their file order.
    {units}
    Returns:
        (t, p): time [s], pressure [Pa], sorted by t.
    """
    name = _FILES["lob_dig1"]
    cols = read_csv(name)
    T, P = _sorted(
        _column(cols, name, "T_t_sqrt_g_over_H", "T"),
        _column(cols, name, "p_over_rho_g_H", "P", "p"),
    )
    if nondimensional:
        return T, P
    ts, ps = _lob_scales(rho)
    return T * ts, P * ps


for _f in (lobovsky_pressure, lobovsky_sensor2_band, lobovsky_sensor1_digitised):
    _f.__doc__ = _f.__doc__.replace("{units}", _LOB_UNITS_DOC)
del _f


# ----------------------------------------------------------------------------- lid-driven cavity


def _ghia(key: str, coord: str, comp: str, re: int) -> tuple[np.ndarray, np.ndarray]:
    name = _FILES[key]
    cols = read_csv(name)
    available = sorted(int(k.split("Re")[-1]) for k in cols if k.lower().startswith(f"{comp}_re"))
    if int(re) not in available or float(re) != int(re):
        raise ValueError(f"Ghia et al. 1982 {comp}-profile: Re must be one of {available} (got {re!r})")
    return _sorted(_column(cols, name, coord), _column(cols, name, f"{comp}_Re{int(re)}"))


def ghia_u_vertical(re: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Ghia, Ghia & Shin (1982) J. Comput. Phys. 48:387-411, Table I: u along the vertical
    centreline x = 0.5 of the lid-driven unit square (lid y = 1 moving in +x at speed 1),
    129 x 129 multigrid.

    Args:
        re: Reynolds number U L / nu, 100 or 400 (the columns in the file).

    Returns:
        (y, u): y = y/L from 0 (bottom) to 1 (lid), ascending; u = u/U_lid, 0 at y = 0 and 1
        at y = 1; non-dimensional, 17 points.
    """
    return _ghia("ghia_u", "y", "u", re)


def ghia_v_horizontal(re: int = 400) -> tuple[np.ndarray, np.ndarray]:
    """Ghia, Ghia & Shin (1982) J. Comput. Phys. 48:387-411, Table II: v along the
    horizontal centreline y = 0.5 of the lid-driven unit square (lid speed 1).

    At Re = 400 the printed value at x = 0.9063 (-0.23827) is widely held to be a misprint
    (the profile is not smooth there); it is returned as printed.

    Args:
        re: Reynolds number U L / nu, 100 or 400.

    Returns:
        (x, v): x = x/L from 0 (left wall) to 1 (right wall), ascending; v = v/U_lid, 0 at
        both walls; non-dimensional, 17 points.
    """
    return _ghia("ghia_v", "x", "v", re)
