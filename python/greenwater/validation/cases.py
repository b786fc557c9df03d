"""The validation cases of the flow solver (issue 4), each ending with its comparison chart and one
line of figures (error against the reference, wall time, points, steps, point-steps per second).

    greenwater validate still_water|dam_break|lobovsky|cavity|sloshing|sudden_stop|determinism|all [--quick]
        [--output DIR]

``--quick`` runs the coarse versions the default test suite also runs; without it, the documented
resolutions (minutes to tens of minutes on 2 cores). Case files live in ``cases/``; the functions
here vary their resolution and extract the comparisons.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

G = 9.81


def _repo() -> Path:
    for start in (Path.cwd(), Path(__file__).resolve()):
        for d in [start, *start.parents]:
            if (d / "pyproject.toml").exists() and (d / "cases").is_dir():
                return d
    raise FileNotFoundError("cases/ not found: run from the greenwater repository")


def load(name: str, file: str = "case.json") -> dict:
    with open(_repo() / "cases" / name / file, encoding="utf-8") as f:
        return json.load(f)


def _simulation(case: dict, name: str):
    import greenwater as gw

    return gw.Simulation(copy.deepcopy(case), base_dir=str(_repo() / "cases"), name=name)


def _run(sim, label: str, **run) -> tuple[float, str | None]:
    """``sim.run(progress=False, **run)`` timed: (wall seconds, None), or with the message of the
    RuntimeError an unstable run stops with (printed after ``label``), so the caller reports what
    was reached."""
    t0 = time.perf_counter()
    try:
        sim.run(progress=False, **run)
        return time.perf_counter() - t0, None
    except RuntimeError as e:
        print(f"{label}: {e}", flush=True)
        return time.perf_counter() - t0, str(e)


def _figures(label: str, sim, wall: float, **errors) -> dict:
    steps = max(sim.steps, 1)
    n = np.asarray(sim.log["fluid_points"], float)
    rec = {"case": label, "points": int(sim.initial_points), "steps": int(sim.steps), "wall_time_s": wall,
           "point_steps_per_second": float(n.sum() / wall) if wall > 0 else 0.0,
           "wall_s_per_simulated_s": wall / sim.time if sim.time > 0 else None, **errors}
    text = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in rec.items() if k != "case")
    print(f"{label}: {text}", flush=True)
    del steps
    return rec


# ---- still water -------------------------------------------------------------------------------------------
def still_water(out: Path, dimensions: int = 2, spacing: float | None = None, until: float = 2.0) -> dict:
    """Hydrostatic tank: probe pressure against rho g h, h below the initial free surface and below the
    measured one (wave probe w0: the surface settles as the wall layers pack), the largest spurious
    speed against sqrt(g H), volume drift, points lost."""
    case = load(f"still_water_{dimensions}d")
    if spacing:
        case["resolution"]["spacing"] = spacing
    sim = _simulation(case, f"still_water_{dimensions}d")
    t0 = time.perf_counter()
    sim.run(until=until, output=out / f"still_water_{dimensions}d", progress=False)
    wall = time.perf_counter() - t0
    rho = case["fluid"]["density"]
    depth = case["patches"]["water"]["points"][0][-1] if dimensions == 2 else case["patches"]["water"]["points"][0][2]
    probes = np.asarray(case["probes"], float)
    p = sim.probes
    last = slice(-max(1, len(p["time"]) // 20), None)  # the last 5 % of the run, averaged
    errors, errors_surface = [], []
    surface = float(np.nanmean(p["w0"][last])) if "w0" in p else depth  # the measured free surface
    for k, q in enumerate(probes):
        exact = rho * G * (depth - q[-1])
        errors.append(float(np.mean(p[f"p{k}"][last]) / exact - 1))
        errors_surface.append(float(np.mean(p[f"p{k}"][last]) / (rho * G * (surface - q[-1])) - 1))
    speed = np.asarray(sim.log["max_speed"], float)
    vol = np.asarray(sim.log["volume"], float)
    rec = _figures(f"still water {dimensions}D", sim, wall,
                   pressure_error_max=float(max(abs(e) for e in errors)),
                   pressure_error_vs_measured_surface_max=float(max(abs(e) for e in errors_surface)),
                   surface_settlement_m=float(depth - surface),
                   spurious_speed_over_sqrt_gH=float(speed[len(speed) // 2:].max() / math.sqrt(G * depth)),
                   volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))),
                   points_removed=int(sim.last_summary["points_removed"]))
    from greenwater.validation.compare import plot_time_series

    series = [(f"p{k} / (rho g h)", p["time"], p[f"p{k}"] / (rho * G * (depth - q[-1]))) for k, q in enumerate(probes)]
    plot_time_series(series, out / f"still_water_{dimensions}d.png", ylabel="p / (rho g h)",
                     title=f"Still water {dimensions}D: probe pressure against hydrostatics")
    return rec


# ---- dam break ---------------------------------------------------------------------------------------------
def _surge_front(sim, a: float):
    x = sim.positions
    near = x[:, 1] < 3 * sim.spacing
    return (x[near, 0].max() + 0.5 * sim.spacing) / a


def _residual_height(sim, a: float):
    x = sim.positions
    wall = x[:, 0] < 0.05 * a
    return (x[wall, 1].max() + 0.5 * sim.spacing) / a if wall.any() else math.nan


#: The converged numerical references of the dam break (cases/dam_break_2d/reference/README.md):
#: non-dimensional front and residual height of the a x 2a column, valid for T <= 2.8, before the
#: front meets the far wall (the tank's height and a do not enter until then).
CONVERGED = {"interFoam": "interfoam_a1m_80.csv", "greenwater": "greenwater_a1m_100.csv"}
CONVERGED_RANGE = (0.4, 2.8)


def converged_reference(which: str = "interFoam") -> dict:
    """{"T", "front", "height"} of one converged dam-break reference (see CONVERGED)."""
    path = _repo() / "cases" / "dam_break_2d" / "reference" / CONVERGED[which]
    data = np.genfromtxt(path, delimiter=",", names=True, comments="#")
    return {"T": np.asarray(data["T"], float), "front": np.asarray(data["x_front_over_a"], float),
            "height": np.asarray(data["height_over_a"], float)}


def converged_error(T, values, which: str = "interFoam", quantity: str = "front") -> float:
    """RMS of a simulated series off a converged reference over CONVERGED_RANGE, at the reference's
    times (the simulation linearly interpolated)."""
    ref = converged_reference(which)
    T = np.asarray(T, float)
    lo, hi = CONVERGED_RANGE
    sel = (ref["T"] >= max(lo, T.min())) & (ref["T"] <= min(hi, T.max())) & np.isfinite(ref[quantity])
    if not sel.any():
        return math.nan
    e = np.interp(ref["T"][sel], T, np.asarray(values, float)) - ref[quantity][sel]
    return float(np.sqrt(np.nanmean(e ** 2)))


def _merge(case: dict, overrides: dict | None) -> dict:
    """``case`` with the nested fields of ``overrides`` replaced (other settings left alone)."""
    out = copy.deepcopy(case)
    for k, v in (overrides or {}).items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def dam_break(out: Path, ratios=(20, 40), t_end: float = 0.26, overrides: dict | None = None) -> list:
    """2D dam break (a = 0.146 m): surge front Z = x/a and residual height H = h/a against
    T = t sqrt(2 g / a), at the given resolutions a / Delta, against the converged numerical
    references (interFoam at 320^2 cells, T = 0.4-2.8; greenwater at 20 000 points agrees within 0.03 a) and the
    experiments of Martin & Moyce (1952) and Koshizuka & Oka (1996) up to T = 3. ``overrides``:
    case fields to change (e.g. {"reordering": {"velocity": "take_back"}})."""
    from greenwater.validation import compare, reference as ref

    case = _merge(load("dam_break_2d"), overrides)
    a = 0.146
    Tm, Zm = ref.martin_moyce_surge_front()
    Tk, Zk = ref.koshizuka_oka_surge_front()
    conv = converged_reference("interFoam")
    series, heights, records, costs = [], [], [], []
    for r in ratios:
        c = copy.deepcopy(case)
        c["resolution"]["spacing"] = a / r
        sim = _simulation(c, f"dam_break_2d_a{r}")
        T, Z, H = [], [], []

        def sample(s, row):
            T.append(s.time * math.sqrt(2 * G / a))
            Z.append(_surge_front(s, a))
            H.append(_residual_height(s, a))

        t0 = time.perf_counter()
        sim.run(until=t_end, output=out / f"dam_break_2d_a{r}", progress=False, callback=sample)
        wall = time.perf_counter() - t0
        T, Z, H = np.asarray(T), np.asarray(Z), np.asarray(H)
        em = compare.surge_front_error(T, Z, Tm, Zm)
        ek = compare.surge_front_error(T, Z, Tk, Zk)
        ez = converged_error(T, Z, "interFoam", "front")
        eh = converged_error(T, H, "interFoam", "height")
        series.append((f"greenwater a/Δ = {r} ({sim.initial_points} points)", T, Z))
        heights.append((f"greenwater a/Δ = {r}", T, H))
        records.append(_figures(f"dam break 2D a/Δ={r}", sim, wall, rms_Z_converged=ez, rms_H_converged=eh,
                                rms_Z_martin_moyce=em["rms"], max_Z_martin_moyce=em["max_abs"],
                                rms_Z_koshizuka_oka=ek["rms"]))
        costs.append(("surge front vs converged (interFoam 320²)", wall, ez))
        costs.append(("surge front vs Martin & Moyce", wall, em["rms"]))
        np.savetxt(out / f"dam_break_2d_a{r}" / "surge_front.csv", np.c_[T, Z, H], delimiter=",", header="T,Z,H",
                   comments="")
    keep = conv["T"] <= 3.0
    series.append(("converged: interFoam 320² cells", conv["T"][keep], conv["front"][keep]))
    heights.append(("converged: interFoam 320² cells", conv["T"][keep], conv["height"][keep]))
    compare.plot_surge_front(series, out / "dam_break_2d_surge_front.png")
    from greenwater.validation.compare import plot_time_series

    plot_time_series(heights, out / "dam_break_2d_residual_height.png", ylabel="H = h/a",
                     title="Dam break: residual height at the left wall", xlabel="T = t sqrt(2g/a)")
    compare.plot_error_vs_cost(costs, out / "dam_break_2d_error_vs_cost.png", ylabel="rms error of Z = x/a")
    return records


# ---- Lobovsky et al. 2014 ----------------------------------------------------------------------------------
def lobovsky(out: Path, dimensions: int = 2, spacing: float = 0.01, until: float = 0.6) -> dict:
    """Dam break H = 300 mm against the downstream wall: sensors 1 (3 mm) and 2 (15 mm), peak and
    impulse, and the oscillation index of the impact signal."""
    return lobovsky_resolutions(out, dimensions, (spacing,), until)[0]


def lobovsky_resolutions(out: Path, dimensions: int, spacings, until: float = 0.6) -> list:
    """`lobovsky` at several spacings, all on one chart per sensor."""
    from greenwater.validation import compare, reference as ref

    records, series = [], {1: [], 2: []}
    for spacing in spacings:
        case = load(f"lobovsky_{dimensions}d")
        case["resolution"]["spacing"] = spacing
        tag = f"lobovsky_{dimensions}d" + ("" if len(spacings) == 1 else f"_{1000 * spacing:g}mm")
        sim = _simulation(case, tag)
        wall, stopped = _run(sim, f"Lobovsky {dimensions}D", until=until, output=out / tag)
        p = sim.probes
        t = p["time"]
        rec = {}
        window = (0.35, min(until, 0.6))
        for k, sensor in enumerate((1, 2)):
            te, pe = ref.lobovsky_pressure(sensor)
            sim_stats = compare.pressure_peak_and_impulse(t, p[f"p{k}"], window)
            exp_stats = compare.pressure_peak_and_impulse(te, pe, window)
            rec[f"sensor{sensor}_peak_Pa"] = sim_stats["peak"]
            rec[f"sensor{sensor}_peak_experiment_Pa"] = exp_stats["peak"]
            rec[f"sensor{sensor}_t_peak_s"] = sim_stats["t_peak"]
            rec[f"sensor{sensor}_t_peak_experiment_s"] = exp_stats["t_peak"]
            # arrival: the first rise through a quarter of the experimental peak
            level = 0.25 * exp_stats["peak"]
            rec[f"sensor{sensor}_t_impact_s"] = compare.first_crossing(t, p[f"p{k}"], level, window)
            rec[f"sensor{sensor}_t_impact_experiment_s"] = compare.first_crossing(te, pe, level, window)
            rec[f"sensor{sensor}_impulse_Pa_s"] = sim_stats["impulse"]
            rec[f"sensor{sensor}_impulse_experiment_Pa_s"] = exp_stats["impulse"]
            rec[f"sensor{sensor}_oscillation_index"] = compare.oscillation_index(t, p[f"p{k}"], window)
            # fast content after the impact (rms off a 2 ms running mean), simulation and experiment
            after = (0.43, min(until, 0.5))
            rec[f"sensor{sensor}_noise_Pa"] = compare.signal_noise(t, p[f"p{k}"], after)
            rec[f"sensor{sensor}_noise_experiment_Pa"] = compare.signal_noise(te, pe, after)
            series[sensor].append((f"greenwater {dimensions}D Δ = {1000 * spacing:g} mm", t, p[f"p{k}"]))
        rec["stopped"] = stopped
        rec["time_reached_s"] = sim.time
        records.append(_figures(f"Lobovsky H=300 {dimensions}D Δ={1000 * spacing:g}mm", sim, wall, **rec))
    for sensor in (1, 2):
        compare.plot_lobovsky_pressure(series[sensor], sensor, out / f"lobovsky_{dimensions}d_sensor{sensor}.png")
    return records


# ---- lid-driven cavity -------------------------------------------------------------------------------------
def _centreline(sim, axis: int, component: int, n: int = 41):
    """Velocity on a centreline by Shepard interpolation (3.4) over points within 1.5 Delta."""
    x, u = sim.positions, sim.velocities
    c = np.linspace(0.5 / n, 1 - 0.5 / n, n)
    h = 1.5 * sim.spacing
    out = []
    for v in c:
        q = np.array([0.5, v]) if axis == 0 else np.array([v, 0.5])
        w = np.maximum(0.0, 1.0 - np.linalg.norm(x - q, axis=1) / h)
        out.append((w * u[:, component]).sum() / w.sum() if w.sum() > 0 else np.nan)
    return c, np.asarray(out)


def cavity(out: Path, resolutions=(50, 100), until: float = 30.0) -> list:
    """Re = 400 lid-driven cavity: centreline profiles against Ghia et al. (1982) at n x n points."""
    from greenwater.validation import compare, reference as ref

    case = load("cavity_re400")
    gy, gu = ref.ghia_u_vertical(400)
    gx, gv = ref.ghia_v_horizontal(400)
    su, sv, records, costs = [], [], [], []
    for n in resolutions:
        c = copy.deepcopy(case)
        c["resolution"]["spacing"] = 1.0 / n
        sim = _simulation(c, f"cavity_{n}")
        wall, stopped = _run(sim, f"cavity {n}x{n}", until=until, output=out / f"cavity_{n}")
        if stopped:
            records.append(_figures(f"cavity Re=400 {n}x{n}", sim, wall, stopped=stopped, time_reached_s=sim.time,
                                    rms_u=math.nan, rms_v=math.nan))
            continue
        y, u = _centreline(sim, 0, 0)
        x, v = _centreline(sim, 1, 1)
        eu, ev = compare.profile_error(y, u, gy, gu), compare.profile_error(x, v, gx, gv)
        su.append((f"greenwater {n}²", y, u))
        sv.append((f"greenwater {n}²", x, v))
        records.append(_figures(f"cavity Re=400 {n}x{n}", sim, wall, rms_u=eu["rms"], max_u=eu["max_abs"],
                                rms_v=ev["rms"], max_v=ev["max_abs"], stopped=None, time_reached_s=sim.time))
        costs.append(("centreline u rms vs Ghia", wall, eu["rms"]))
    compare.plot_cavity_profiles(su, sv, out / "cavity_re400_profiles.png")
    if costs:
        compare.plot_error_vs_cost(costs, out / "cavity_re400_error_vs_cost.png", ylabel="rms error of u on x = 0.5")
    return records


# ---- sway sloshing, Kishiev et al. ---------------------------------------------------------------------------
#: Thesis table 5.2: the average pressure impulse per period at the left-wall sensor, experiment, Pa s
KISHIEV_IMPULSE = {"case.json": ("H=250mm T=1.0s", 257.2), "case_h120.json": ("H=120mm T=1.5s", 479.0)}


def sloshing(out: Path, spacing: float = 0.005, until: dict | None = None, files=tuple(KISHIEV_IMPULSE)) -> list:
    """Sway sloshing in the 600 x 300 mm tank of Kishiev et al. (thesis §5.5.2), the tank moved as
    eta = A sin(2 pi t / T): the average pressure impulse per period at the sensor after the case's
    statistics.start (greenwater.statistics) against table 5.2, and the sensor's pressure as a chart.
    ``until``: end time per case file (default: the case's end_time)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from greenwater.statistics import impulse_per_period

    records, curves = [], []
    for file in files:
        label, experiment = KISHIEV_IMPULSE[file]
        with open(_repo() / "cases" / "kishiev_sloshing_2d" / file, encoding="utf-8") as f:
            case = json.load(f)
        case["resolution"]["spacing"] = spacing
        end = (until or {}).get(file, case["end_time"])
        tag = f"kishiev_{label.split()[0].replace('=', '').lower()}_{1000 * spacing:g}mm"
        sim = _simulation(case, tag)
        t0 = time.perf_counter()
        stopped = None
        # a blown-up run crawls on with ever shorter steps: stop it once a point is faster than
        # ten times the free-fall speed over the tank's height (2.4 m/s)
        limit = 10 * math.sqrt(2 * G * 0.3)

        def guard(s, row):
            if row["max_speed"] > limit:
                raise RuntimeError(f"unstable: a point at {row['max_speed']:.1f} m/s at t = {s.time:.3f} s "
                                   f"(over {limit:.0f} m/s)")

        try:
            sim.run(until=end, output=out / tag, progress=False, callback=guard)
        except RuntimeError as e:  # report what was reached
            stopped = str(e)
            print(f"Kishiev {label}: {e}", flush=True)
        wall = time.perf_counter() - t0
        t, p = sim.probes["time"], sim.probes["tank.p0"]
        period = sim.motion_period()
        start = min(case["statistics"]["start"], max(0.0, sim.time - period))
        stats = impulse_per_period(t, p, period, start)
        mean = stats["mean"]
        rec = {"impulse_per_period_Pa_s": mean, "impulse_experiment_Pa_s": experiment,
               "impulse_deviation": None if mean is None else mean / experiment - 1,
               "periods_averaged": stats["periods"], "impulse_std_Pa_s": stats["std"], "statistics_start_s": start,
               "volume_drift_max": float(np.max(np.abs(np.asarray(sim.log["volume"]) / sim.initial_volume - 1)))
               if sim.log["volume"] else 0.0, "stopped": stopped, "time_reached_s": sim.time}
        records.append(_figures(f"Kishiev sloshing {label} Δ={1000 * spacing:g}mm", sim, wall, **rec))
        curves.append((label, t, p, mean, experiment, stopped))
    fig, axes = plt.subplots(len(curves), 1, figsize=(8, 2.8 * len(curves)), squeeze=False)
    for ax, (label, t, p, mean, experiment, stopped) in zip(axes[:, 0], curves):
        ax.plot(t, p, lw=0.6, color="C0", label=f"greenwater Δ = {1000 * spacing:g} mm")
        ax.axhline(0, color="0.6", lw=0.5)
        got = "–" if mean is None else f"{mean:.0f}"
        ax.set_title(f"Kishiev et al., {label}: impulse per period {got} Pa s, experiment {experiment} Pa s"
                     + (" (run stopped early)" if stopped else ""), fontsize=9)
        ax.set_ylabel("sensor pressure [Pa]")
        ax.legend(fontsize=8, loc="upper right")
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out / "kishiev_sloshing_pressure.png", dpi=120)
    plt.close(fig)
    return records


# ---- Ritter's dam break through an open boundary -----------------------------------------------------------
def ritter_depth(x, t: float, h0: float, x0: float, g: float = G) -> np.ndarray:
    """Ritter's (1892) depth on a dry frictionless bed, the dam at x0 removed at t = 0: h0 upstream
    of the rarefaction's head (x0 - c0 t), (2 c0 - (x - x0) / t)^2 / (9 g) up to the front x0 + 2 c0 t,
    c0 = sqrt(g h0), dry beyond."""
    c0 = math.sqrt(g * h0)
    xi = np.asarray(x, float) - x0
    if t <= 0:
        return np.where(xi <= 0, h0, 0.0)
    return np.where(xi < -c0 * t, h0, np.where(xi > 2 * c0 * t, 0.0, (2 * c0 - xi / t) ** 2 / (9 * g)))


def _column_depth(x, spacing: float, edges) -> np.ndarray:
    """The depth in each bin: the points' area (spacing^d per point, d = 2) over the bin's width."""
    n, _ = np.histogram(np.asarray(x, float), bins=edges)
    return n * spacing ** 2 / np.diff(edges)


def ritter(out: Path, spacings=(0.02, 0.01, 0.005), times=(0.2, 0.4, 0.6), reflection_spacing: float = 0.01,
           reflection_until: float = 2.0) -> list:
    """The dam break of cases/ritter_open_2d on a dry frictionless bed against Ritter's solution,
    at each spacing: the depth (the points' area per 4 cm of channel) against Ritter's over the
    rarefaction, from its head to three quarters of the way to the front, RMS in units of h0 at
    each of ``times`` and over them (before the rarefaction reflected from the upstream wall, at
    x0 / c0 = 0.71 s, reaches that span; early on the flow is not yet hydrostatic, as Ritter's
    shallow-water solution assumes); the front (the furthest point) and its speed over the times
    against 2 c0. Then the open boundary: the same run in a channel twice as long, whose end the
    water does not reach by ``reflection_until``, against the 3 m one at 2.5 and 2.86 m: the
    largest depth difference and the mean one where the water is (what a reflection would raise),
    in units of h0. Charts ritter_depth.png,
    ritter_convergence.png, ritter_open_boundary.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    base = load("ritter_open_2d")
    column = base["patches"]["column"]["points"]
    x0, h0 = column[0][0], column[1][1]
    c0 = math.sqrt(G * h0)
    length = base["patches"]["outlet"]["points"][0][0]
    edges = np.arange(0.0, length + 1e-9, 0.04)
    xc = 0.5 * (edges[1:] + edges[:-1])
    records, profiles = [], {}
    for dx in spacings:
        case = copy.deepcopy(base)
        case["resolution"]["spacing"] = dx
        case["end_time"] = max(times)
        tag = f"ritter_{1000 * dx:g}mm"
        sim = _simulation(case, tag)
        t0 = time.perf_counter()
        errs, fronts, prof = [], [], []
        for t in times:
            sim.run(until=t, output=out / tag, progress=False)
            x = sim.positions[:, 0]
            h = _column_depth(x, dx, edges)
            xi = xc - x0
            span = (xi > -c0 * t) & (xi < 1.5 * c0 * t)
            errs.append(float(np.sqrt(np.mean((h[span] - ritter_depth(xc[span], t, h0, x0)) ** 2))) / h0)
            fronts.append(float(x.max()))
            prof.append(h)
        wall = time.perf_counter() - t0
        speed = float(np.polyfit(times, fronts, 1)[0])
        profiles[dx] = prof
        records.append(_figures(f"Ritter dam break Δ={1000 * dx:g}mm", sim, wall, spacing_m=dx,
                                depth_rms_h0=float(np.sqrt(np.mean(np.square(errs)))),
                                depth_rms_h0_at={f"{t:g}": e for t, e in zip(times, errs)},
                                front_m={f"{t:g}": f for t, f in zip(times, fronts)},
                                front_ritter_m={f"{t:g}": x0 + 2 * c0 * t for t in times},
                                front_speed_m_s=speed, front_speed_error=speed / (2 * c0) - 1,
                                volume_drift_max=float(np.max(np.abs(np.asarray(sim.log["volume"]) / sim.initial_volume - 1))),
                                time_reached_s=sim.time))
    # the open boundary: the 3 m channel against one twice as long
    series = {}
    probes = (2.5, 2.86)
    for factor in (1, 2):
        case = copy.deepcopy(base)
        case["resolution"]["spacing"] = reflection_spacing
        end = length * factor
        case["patches"]["channel"]["points"][-1] = [end, 0.0]
        case["patches"]["outlet"]["points"] = [[end, p[1]] for p in base["patches"]["outlet"]["points"]]
        case["domain"]["max"][0] = end + 0.5
        case["end_time"] = reflection_until
        tag = f"ritter_open_{factor * length:g}m"
        sim = _simulation(case, tag)
        ts = np.arange(0.05, reflection_until + 1e-9, 0.05)
        rows = []
        t0 = time.perf_counter()
        for t in ts:
            sim.run(until=t, output=out / tag, progress=False)
            x = sim.positions[:, 0]
            rows.append([float(np.sum((x > p - 0.04) & (x < p + 0.04))) * reflection_spacing ** 2 / 0.08 for p in probes])
        series[factor] = (ts, np.asarray(rows), int(sum(sim.log["removed"])), sim, time.perf_counter() - t0)
    ts, short, removed, sim_short, wall_short = series[1]
    long_ = series[2][1]
    diff = float(np.max(np.abs(short - long_))) / h0
    wet = long_ > 0
    bias = float(np.mean((short - long_)[wet])) / h0 if wet.any() else math.nan  # a reflection would raise it
    out_volume = removed * reflection_spacing ** 2
    records.append(_figures(f"Ritter open boundary Δ={1000 * reflection_spacing:g}mm", sim_short, wall_short,
                            depth_difference_max_h0=diff, depth_difference_mean_h0=bias, points_left=removed, volume_left_m2=out_volume,
                            volume_left_fraction=out_volume / (x0 * h0), time_reached_s=sim_short.time))
    fig, axes = plt.subplots(len(times), 1, figsize=(7, 2.3 * len(times)), sharex=True)
    xs = np.linspace(0, length, 601)
    for ax, (i, t) in zip(np.atleast_1d(axes), enumerate(times)):
        ax.plot(xs, ritter_depth(xs, t, h0, x0), "k--", lw=1, label="Ritter (1892)")
        for dx in spacings:
            ax.step(xc, profiles[dx][i], where="mid", lw=0.9, label=f"greenwater Δ = {1000 * dx:g} mm")
        ax.set_ylabel("depth [m]")
        ax.set_title(f"t = {t:g} s", fontsize=9)
        ax.set_ylim(0, 1.15 * h0)
    np.atleast_1d(axes)[0].legend(fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("x [m]")
    fig.tight_layout()
    fig.savefig(out / "ritter_depth.png", dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(4.8, 3.6))
    rec = [r for r in records if "spacing_m" in r]
    d = np.array([r["spacing_m"] for r in rec])
    ax.loglog(1000 * d, [100 * r["depth_rms_h0"] for r in rec], "o-", label="depth RMS / h0")
    ax.loglog(1000 * d, [100 * abs(r["front_speed_error"]) for r in rec], "s-", label="|front speed error|")
    ax.set_xticks(1000 * d, [f"{1000 * x:g}" for x in d])
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("spacing Δ [mm]")
    ax.set_ylabel("error [%]")
    ax.legend(fontsize=7)
    ax.set_title("Ritter dam break under refinement", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "ritter_convergence.png", dpi=130)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 3))
    for j, p in enumerate(probes):
        ax.plot(ts, short[:, j], lw=1.0, color=f"C{j}", label=f"x = {p:g} m, open end at {length:g} m")
        ax.plot(ts, long_[:, j], lw=1.0, ls="--", color=f"C{j}", label=f"x = {p:g} m, channel {2 * length:g} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("depth [m]")
    ax.set_title(f"Open boundary: largest depth difference {100 * diff:.1f} % of h0", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "ritter_open_boundary.png", dpi=120)
    plt.close(fig)
    return records


# ---- LNG tank section, Bunnik & Huijsmans ------------------------------------------------------------------
#: Thesis table 5.3: the average pressure impulse per period at the sensor after t = 15 s, experiment, Pa s
LNG_IMPULSE = 9668.0


def lng_tank(out: Path, spacing: float | None = None, until: float = 30.0, start: float = 15.0,
             file: str = "case.json") -> dict:
    """The swaying LNG tank section of thesis §5.5.3 (cases/lng_tank_2d): the average pressure
    impulse per period at the sensor over the whole periods after ``start`` against table 5.3
    (9668 Pa s), and the sensor's pressure as a chart (lng_tank_pressure.png, or
    lng_tank_pressure_appendix_j.png). ``file``: case.json (greenwater's defaults) or
    appendix_j.json (the thesis's input file as printed: single precision, BDF2, 200 Krylov
    iterations). ``spacing``: None keeps the file's 10 mm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from greenwater.statistics import impulse_per_period

    case = load("lng_tank_2d", file)
    if spacing is not None:
        case["resolution"]["spacing"] = spacing
    dx = case["resolution"]["spacing"]
    case["end_time"] = until
    variant = "" if file == "case.json" else "_" + Path(file).stem
    tag = f"lng_tank_{1000 * dx:g}mm{variant}"
    sim = _simulation(case, tag)
    wall, stopped = _run(sim, "LNG tank", until=until, output=out / tag)
    t, p = sim.probes["time"], sim.probes["tank.p0"]
    period = sim.motion_period()
    start = min(start, max(0.0, sim.time - period))
    stats = impulse_per_period(t, p, period, start)
    mean = stats["mean"]
    cap = int(sim.settings.max_iterations)  # the file's, or the default
    capped = int(np.sum(np.asarray(sim.log["iterations"]) >= cap))
    rec = _figures(f"LNG tank Δ={1000 * dx:g}mm" + ("" if file == "case.json" else f" ({file})"), sim, wall, impulse_per_period_Pa_s=mean,
                   impulse_experiment_Pa_s=LNG_IMPULSE,
                   impulse_deviation=None if mean is None else mean / LNG_IMPULSE - 1,
                   periods_averaged=stats["periods"], impulse_std_Pa_s=stats["std"], statistics_start_s=start,
                   solves_at_iteration_cap=capped,
                   volume_drift_max=float(np.max(np.abs(np.asarray(sim.log["volume"]) / sim.initial_volume - 1)))
                   if sim.log["volume"] else 0.0, stopped=stopped, time_reached_s=sim.time)
    fig, ax = plt.subplots(figsize=(8, 3.0))
    ax.plot(t, p, lw=0.6, label=f"greenwater Δ = {1000 * dx:g} mm")
    ax.axvline(start, color="0.6", lw=0.8, ls=":", label="statistics start")
    got = "–" if mean is None else f"{mean:.0f}"
    ax.set_title(f"LNG tank section: impulse per period {got} Pa s, experiment {LNG_IMPULSE:.0f} Pa s"
                 + (" (run stopped early)" if stopped else ""), fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("sensor pressure [Pa]")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out / f"lng_tank_pressure{variant}.png", dpi=120)
    plt.close(fig)
    return rec


# ---- sudden stop, Khezzar et al. ---------------------------------------------------------------------------
SUDDEN_STOP_TIMES = (1.34, 1.68, 1.94, 2.04, 2.17, 2.44, 2.97)  # s: the snapshots of thesis §5.5.1


def sudden_stop(out: Path, spacing: float = 0.005, times=SUDDEN_STOP_TIMES) -> dict:
    """The container of Khezzar et al. (thesis §5.5.1) accelerated and then stopped: the free
    surface at the thesis's snapshot times in the container's frame, as one image
    (sudden_stop_snapshots.png), the run-up on the front wall after the stop and the volume drift."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    case = load("sudden_stop_2d")
    case["resolution"]["spacing"] = spacing
    tag = f"sudden_stop_{1000 * spacing:g}mm"
    sim = _simulation(case, tag)
    body = sim.bodies["container"]
    shots, runup, stopped = [], 0.0, None
    t0 = time.perf_counter()

    def watch(s, row):
        nonlocal runup
        if s.time > 1.98:  # the run-up on the front wall (the last 2 spacings), container frame
            x = s.positions - (body.position - body.centre0)
            near = x[:, 0] > 0.55 - 2 * spacing
            if near.any():
                runup = max(runup, float(x[near, 1].max()))

    try:
        for k, t in enumerate(times):
            sim.run(until=t, output=out / tag, progress=False, callback=watch)
            shots.append((t, sim.positions - (body.position - body.centre0)))
    except RuntimeError as e:
        stopped = str(e)
        print(f"sudden stop: {e}", flush=True)
    wall = time.perf_counter() - t0
    fig, axes = plt.subplots(len(times), 1, figsize=(6.4, 1.25 * len(times) + 0.6), sharex=True)
    for ax, (t, x) in zip(axes, shots):
        ax.plot([0, 0.55, 0.55, 0, 0], [0, 0, 0.175, 0.175, 0], color="k", lw=0.8)
        ax.scatter(x[:, 0], x[:, 1], s=0.6, color="C0", lw=0)
        ax.set_aspect("equal")
        ax.set_ylim(-0.01, 0.185)
        ax.text(0.01, 0.15, f"t = {t:.2f} s", fontsize=8)
        ax.set_yticks([])
    axes[-1].set_xlabel("x in the container [m]")
    fig.suptitle(f"Sudden stop (Khezzar et al.), greenwater Δ = {1000 * spacing:g} mm; stopped at t = 1.98 s", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "sudden_stop_snapshots.png", dpi=130)
    plt.close(fig)
    vol = np.asarray(sim.log["volume"], float)
    return _figures(f"sudden stop Δ={1000 * spacing:g}mm", sim, wall, runup_front_wall_m=runup,
                    volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))) if len(vol) else 0.0,
                    snapshots=len(shots), stopped=stopped, time_reached_s=sim.time)


def sloshing_long_run(out: Path, spacing: float = 0.01, periods: int = 100) -> dict:
    """Kishiev H = 120 mm for ``periods`` periods (issue: 100): the largest fluid volume change, the
    points lost, and the pressure impulse per period over the last half of the periods, with its
    drift (a straight line through them, its change over that half against their mean); chart
    kishiev_long_run_impulse.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from greenwater.statistics import impulse_per_period

    with open(_repo() / "cases" / "kishiev_sloshing_2d" / "case_h120.json", encoding="utf-8") as f:
        case = json.load(f)
    period = float(case["patches"]["tank"]["oscillation"]["period"])
    case["resolution"]["spacing"] = spacing
    case["end_time"] = periods * period
    tag = f"kishiev_long_run_{1000 * spacing:g}mm"
    sim = _simulation(case, tag)
    wall, stopped = _run(sim, "long run", output=out / tag)
    p = sim.probes
    imp = impulse_per_period(p["time"], p["tank.p0"], period, 0.0)["impulses"]
    half = imp[len(imp) // 2:]
    k = np.arange(len(half), dtype=float)
    slope = float(np.polyfit(k, half, 1)[0]) if len(half) > 2 else float("nan")
    mean = float(np.mean(half)) if half else float("nan")
    vol = np.asarray(sim.log["volume"], float)
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    ax.plot(np.arange(1, len(imp) + 1), imp, "o-", ms=2, lw=0.8, label=f"greenwater Δ = {1000 * spacing:g} mm")
    ax.axhline(KISHIEV_IMPULSE["case_h120.json"][1], color="k", ls="--", lw=0.8, label="experiment (Kishiev et al.)")
    ax.set_xlabel("period")
    ax.set_ylabel("pressure impulse per period [Pa s]")
    ax.set_ylim(0, None)
    ax.legend(fontsize=7)
    ax.set_title(f"Kishiev H = 120 mm, T = {period:g} s: {len(imp)} periods", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "kishiev_long_run_impulse.png", dpi=130)
    plt.close(fig)
    return _figures(f"Kishiev H=120 long run Δ={1000 * spacing:g}mm", sim, wall, periods=len(imp),
                    impulse_last_half_mean_Pa_s=mean, impulse_last_half_std_Pa_s=float(np.std(half)) if half else None,
                    impulse_last_half_drift=slope * len(half) / mean if half else None,
                    volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))) if len(vol) else 0.0,
                    points_removed=int(sim.last_summary["points_removed"]), stopped=stopped, time_reached_s=sim.time)


# ---- free bodies ------------------------------------------------------------------------------------------
def _wedge_reference(name: str) -> np.ndarray:
    """(t [ms], v [m/s]) of a copy kept in cases/wedge_entry_2d (sources in its header), in time order."""
    data = np.genfromtxt(_repo() / "cases" / "wedge_entry_2d" / name, delimiter=",", comments="#", skip_header=1)
    return data[np.argsort(data[:, 0])]


WEDGE_EXPERIMENT = "yettou2006_wedge_freefall_velocity_exp.csv"
WEDGE_BEM = "zhao_faltinsen1993_BEM_wedge_freefall_velocity.csv"


def wedge_entry(out: Path, spacings=(0.01, 0.005), until: float = 0.025, loads_compared: bool = True) -> list:
    """The free-falling wedge of Yettou et al. (2006): its downward speed during entry against the
    experiment and the BEM of Zhao & Faltinsen (1993), the RMS difference over the first 20 ms,
    at each spacing (wedge_entry_velocity.png); with ``loads_compared`` the first spacing again
    with the wedge moved by the sum over its boundary points instead of the integral over its
    geometry (thesis §2.8.2's two ways to the load)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    exp, bem = _wedge_reference(WEDGE_EXPERIMENT), _wedge_reference(WEDGE_BEM)
    runs = [(sp, "surface") for sp in spacings] + ([(spacings[0], "points")] if loads_compared else [])
    records, curves = [], []
    for spacing, loads in runs:
        case = load("wedge_entry_2d")
        case["resolution"]["spacing"] = spacing
        case["patches"]["wedge"]["loads"] = loads
        tag = f"wedge_entry_{1000 * spacing:g}mm" + ("" if loads == "surface" else "_points")
        sim = _simulation(case, tag)
        wedge = sim.bodies["wedge"]
        t, v = [0.0], [-float(wedge.velocity[1])]

        def sample(s, row):
            t.append(s.time)
            v.append(-float(wedge.velocity[1]))

        t0 = time.perf_counter()
        sim.run(until=until, output=out / tag, progress=False, callback=sample)
        wall = time.perf_counter() - t0
        t, v = np.asarray(t), np.asarray(v)
        err = {}
        for name, ref in (("experiment", exp), ("bem", bem)):
            m = ref[:, 0] <= 20.0
            err[name] = float(np.sqrt(np.mean((np.interp(ref[m, 0] * 1e-3, t, v) - ref[m, 1]) ** 2)))
        curves.append((f"greenwater Δ = {1000 * spacing:g} mm" + ("" if loads == "surface" else ", point loads"), t, v))
        records.append(_figures(f"wedge entry Δ={1000 * spacing:g}mm loads={loads}", sim, wall,
                                rms_velocity_experiment_m_s=err["experiment"], rms_velocity_bem_m_s=err["bem"],
                                velocity_20ms_m_s=float(np.interp(0.02, t, v)),
                                velocity_20ms_experiment_m_s=float(np.interp(20.0, exp[:, 0], exp[:, 1])),
                                sound_speed=sim.sound_speed))
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.plot(exp[:, 0], exp[:, 1], "ko", ms=3, label="experiment (Yettou et al. 2006)")
    ax.plot(bem[:, 0], bem[:, 1], "k--", lw=1, label="BEM (Zhao & Faltinsen 1993)")
    for label, t, v in curves:
        ax.plot(1e3 * t, v, lw=1.3, label=label)
    ax.set_xlabel("t after entry [ms]")
    ax.set_ylabel("downward speed of the wedge [m/s]")
    ax.set_xlim(0, 1e3 * until)
    ax.set_ylim(0, 5.5)
    ax.set_title("Free-falling wedge, 25° deadrise, 94 kg/m, 5.05 m/s at entry", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "wedge_entry_velocity.png", dpi=130)
    plt.close(fig)
    return records


def floating_box_convergence(out: Path, runs: list) -> None:
    """floating_box_convergence.png: the settled draft's error against the spacing, log-log, with
    the first-order slope through the finest run (``validate floating_box --fine``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    dx = np.array([r["spacing_m"] for r in runs])
    err = np.array([abs(r["draft_error"]) for r in runs])
    fig, ax = plt.subplots(figsize=(4.8, 3.6))
    ax.loglog(1000 * dx, 100 * err, "o-", label="|settled draft error|")
    ax.loglog(1000 * dx, 100 * err[-1] * dx / dx[-1], "k--", lw=0.8, label="first order")
    ax.axhline(2.0, color="r", ls=":", lw=0.8, label="goal 2 %")
    ax.set_xticks(1000 * dx, [f"{1000 * x:g}" for x in dx])
    ax.xaxis.set_minor_locator(matplotlib.ticker.NullLocator())
    ax.set_ylim(min(0.5, 0.5 * err.min() * 100), max(20.0, 2 * err.max() * 100))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax.set_xlabel("spacing Δ [mm]")
    ax.set_ylabel("draft error [%]")
    ax.legend(fontsize=7)
    ax.set_title("Floating box: settled draft under refinement", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "floating_box_convergence.png", dpi=130)
    plt.close(fig)


def floating_box(out: Path, spacing: float = 0.01, until: float = 10.0) -> dict:
    """A box of half the water's density released at zero draft (cases/floating_box_2d): its
    heave against time (floating_box_heave.png), the natural period from the zero crossings, the
    draft averaged over whole periods in the second half of the run against the exact one (half
    its height) and its drift from the first to the last of those periods, and the volume drift."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    case = load("floating_box_2d")
    case["resolution"]["spacing"] = spacing
    case["end_time"] = until
    box = case["patches"]["box"]
    height = box["max"][1] - box["min"][1]
    water = case["patches"]["water"]["points"][0][1]
    exact = 0.5 * height  # half the water's density: half immersed
    tag = f"floating_box_{1000 * spacing:g}mm"
    sim = _simulation(case, tag)
    body = sim.bodies["box"]
    t, y, angle = [0.0], [float(body.position[1])], [0.0]

    def sample(s, row):
        t.append(s.time)
        y.append(float(body.position[1]))
        angle.append(float(body.angle))

    wall, stopped = _run(sim, "floating box", until=until, output=out / tag, callback=sample)
    t, y, angle = np.asarray(t), np.asarray(y), np.asarray(angle)
    # the draft: the water level minus the bottom of the box (its centre minus half the height). The
    # box raises the level of the closed tank (width W) by B draft / W, and the fluid volume's drift
    # dV by dV / W: level = water + (B draft + dV) / W, so draft = (water + dV / W - bottom) / (1 - B / W)
    tank = case["patches"]["tank"]
    width = tank["max"][0] - tank["min"][0]
    breadth = box["max"][0] - box["min"][0]
    vol_t = np.asarray(sim.log["time"], float)
    vol_rel = np.asarray(sim.log["volume"], float) / sim.initial_volume - 1
    dv = np.interp(t, vol_t, vol_rel) * (water - tank["min"][1]) * width if len(vol_t) else 0.0
    draft = (water + dv / width - (y - 0.5 * height)) / (1 - breadth / width)
    eq = water + breadth * exact / width - exact + 0.5 * height  # the centre's height at the exact draft
    s = y - eq
    ups = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))  # upward crossings of the exact position
    cross = t[ups] + (t[ups + 1] - t[ups]) * (-s[ups]) / (s[ups + 1] - s[ups])
    period = float(np.median(np.diff(cross))) if len(cross) > 2 else float("nan")
    late = t >= 0.5 * t[-1]
    if np.isfinite(period) and (t[-1] - 0.5 * t[-1]) > 2 * period:
        starts = np.arange(0.5 * t[-1], t[-1] - period + 1e-12, period)
        means = [float(np.mean(draft[(t >= a) & (t < a + period)])) for a in starts]
    else:
        means = [float(np.mean(draft[late]))]
    settled = float(np.mean(means))
    vol = np.asarray(sim.log["volume"], float)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 5.0), sharex=True)
    ax.plot(t, 1000 * draft, lw=1.0, label=f"greenwater Δ = {1000 * spacing:g} mm")
    ax.axhline(1000 * exact, color="k", ls="--", lw=0.8, label="exact (Archimedes)")
    ax.set_ylabel("draft [mm]")
    ax.legend(fontsize=7)
    ax2.plot(t, np.degrees(angle), lw=1.0)
    ax2.set_ylabel("roll [deg]")
    ax2.set_xlabel("t [s]")
    ax.set_title("Box of half the water's density released at zero draft", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "floating_box_heave.png", dpi=130)
    fig.savefig(out / f"floating_box_heave_{1000 * spacing:g}mm.png", dpi=130)
    plt.close(fig)
    return _figures(f"floating box Δ={1000 * spacing:g}mm", sim, wall, spacing_m=spacing, natural_period_s=period,
                    settled_draft_m=settled, exact_draft_m=exact, draft_error=settled / exact - 1,
                    draft_drift=(means[-1] - means[0]) / exact if len(means) > 1 else 0.0,
                    roll_max_deg=float(np.degrees(np.abs(angle).max())),
                    volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))) if len(vol) else 0.0,
                    stopped=stopped, time_reached_s=sim.time)


# ---- numerical wave tank -----------------------------------------------------------------------------------
def wave_tank(out: Path, spacing: float = 0.02, until: float = 24.0, file: str = "case.json",
              overrides: dict | None = None, tag_suffix: str = "") -> dict:
    """The numerical wave tank (cases/wave_tank_2d): a piston wavemaker's regular wave (thesis table
    5.5 #9) along the tank. The wave height at every wave probe, averaged over the whole periods
    after the wave train's front (group speed) and the ramp have passed, against the target height
    the stroke was made for (Biesel); its largest deviation over two wavelengths from 2 m (two
    depths) on; the phase speed from the crests' arrival between the first and last of those probes
    against theory; the reflection coefficient from the three-probe triple (Mansard & Funke) over
    the last whole periods; the fluid volume's largest change. ``file``: case.json (a piston) or
    case_flap.json; ``overrides``: case sections merged in (nested objects key by key, as in
    dam_break), ``tag_suffix`` added to the run's name. Chart wave_tank_{piston,flap}{tag_suffix}.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from greenwater import waves
    from greenwater.wave_analysis import harmonic_height, phase_profile, reflection, wave_height

    with open(_repo() / "cases" / "wave_tank_2d" / file, encoding="utf-8") as f:
        case = _merge(json.load(f), overrides)
    case["resolution"]["spacing"] = spacing
    case["end_time"] = until
    wm = next((p["wavemaker"] for p in case["patches"].values() if "wavemaker" in p), None)
    if wm is None:  # an inlet and a generating zone, or a momentum source: the target is the waves section's
        w = case["waves"]
        wm = {"type": "source" if case.get("momentum_sources") else "inlet",
              "height": w["height"], "period": w["period"], "depth": w["depth"],
              "ramp": w.get("ramp", 0.0) / w["period"]}
    H, T, depth = wm["height"], wm["period"], wm["depth"]
    # the two wavelengths measured start past the generating zone, or two depths from a wavemaker
    gen = case.get("relaxation_zones", {}).get("generator")
    x_from = gen["max"][0] if gen else 2.0
    theory = waves.Stokes2(height=H, period=T, depth=depth)
    lam, c = theory.wavelength, theory.phase_speed
    kd = theory.wavenumber * depth
    cg = 0.5 * c * (1 + 2 * kd / math.sinh(2 * kd))
    # the nonlinear phase speed of a wave this steep (amplitude dispersion): the stream function's,
    # with no mean mass transport (the closed tank returns the waves' drift as a current)
    try:
        c_fenton = waves.Fenton(height=H, period=T, depth=depth, order=20).phase_speed_zero_mass_flux
    except ValueError:  # beyond the steady waves' limit
        c_fenton = math.nan
    tag = f"wave_tank_{wm['type']}_{1000 * spacing:g}mm{tag_suffix}"
    sim = _simulation(case, tag)
    xs = np.array([w[0] for w in case["wave_probes"]])
    still = case["patches"]["water"]["points"][0][1]
    # The elevation from the water's mass as well: the fluid points in a strip of width w about each
    # probe, N Delta^2 / w above the floor. A probe reads the top point, so a surface layer that
    # loosens (points spread apart) reads as a higher surface; the mass does not.
    w_col = max(0.3, 6 * spacing)
    col_t, col_n = [], []

    def count_columns(sim, row):
        x = np.sort(sim.positions[:, 0])
        col_t.append(sim.time)
        col_n.append(np.searchsorted(x, xs + w_col / 2) - np.searchsorted(x, xs - w_col / 2))

    wall, stopped = _run(sim, "wave tank", until=until, output=out / tag, callback=count_columns)
    p = sim.probes
    t = np.asarray(p["time"], float)
    names = sim.wave_probe_names
    col_t = np.asarray(col_t, float)
    col_eta = np.asarray(col_n, float).reshape(len(col_t), len(xs)) * spacing ** 2 / w_col - still
    ramp = wm["ramp"] * T
    # the height as twice the first harmonic (a probe's elevation is the top point + Delta/2, so its
    # max - min over a period also picks up a point's worth of noise), and crest to trough
    heights, crest_trough, mass_heights, mass_levels = [], [], [], []
    # a travelling wave averaged over the strip keeps sinc(pi w / lambda) of its first harmonic
    sinc = math.sin(math.pi * w_col / lam) / (math.pi * w_col / lam)
    for j, (x, n) in enumerate(zip(xs, names)):
        start = ramp + x / cg + 2 * T  # after the front and the ramp
        periods = math.floor((t[-1] - start) / T)
        e = np.asarray(p[n], float)
        heights.append(harmonic_height(t, e, T, start, start + periods * T) if periods >= 2 else math.nan)
        crest_trough.append(wave_height(t, e, start=start, end=start + periods * T, period=T) if periods >= 2
                            else math.nan)
        mass_heights.append(harmonic_height(col_t, col_eta[:, j], T, start, start + periods * T) / sinc
                            if periods >= 2 else math.nan)
        mass_levels.append(float(np.mean(col_eta[col_t >= t[-1] - 6 * T, j])))
    heights, crest_trough = np.asarray(heights), np.asarray(crest_trough)
    mass_heights, mass_levels = np.asarray(mass_heights), np.asarray(mass_levels)
    # The first harmonics are compared with the target's first harmonic: H for the linear targets
    # (Biesel's stroke, the Airy wave of the momentum source), 2 |a1| of the far field's elevation for
    # an inlet's nonlinear wave (Fenton's at H = 0.2196 m: 0.979 H, its third harmonic raising the
    # crest and the trough's depth); crest to trough is compared with H.
    H1 = H
    if sim.far_field is not None:
        tt = ramp + np.linspace(0.0, 2 * T, 801)
        eta_target = np.array([float(sim.far_field.elevation([x_from, 0.0], ti)) for ti in tt])
        H1 = harmonic_height(tt, eta_target, T, tt[0], tt[-1], harmonics=8)
    level_span = (xs >= x_from) & (xs <= x_from + 2 * lam)  # the two wavelengths' probes
    span = level_span & np.isfinite(heights)  # ... with a measured height
    dev = heights[span] / H1 - 1
    mass_dev = mass_heights[span & np.isfinite(mass_heights)] / H1 - 1
    # phase speed: the first harmonic's phase along the span's probes, over the last six periods
    first, last = np.flatnonzero(span)[[0, -1]] if span.any() else (0, 0)
    late = (t[-1] - 6 * T, t[-1])
    speed, k_scale = math.nan, 1.0
    if span.sum() >= 3 and late[0] > ramp + xs[last] / cg:
        prof = phase_profile(t, [np.asarray(p[names[i]], float) for i in np.flatnonzero(span)], xs[span], T, *late)
        speed = prof["phase_speed"]
        k_scale = prof["wavenumber"] / theory.wavenumber
    triple = [i for i, (x, n) in enumerate(zip(xs, names)) if i >= len(xs) - 3]
    window = max(ramp + xs[triple[-1]] / cg + 2 * T, t[-1] - 6 * T)
    refl = math.nan
    periods = math.floor((t[-1] - window) / T)
    if periods < 2:
        print(f"wave tank: reflection not measured: the run ends at {t[-1]:.3g} s, before two whole periods after "
              f"the wave train is steady at the probe triple ({window:.3g} s); run to {window + 2 * T:.3g} s or more",
              flush=True)
    else:
        try:
            r = reflection(t, [np.asarray(p[names[i]], float) - still for i in triple], xs[triple], depth,
                           start=window, end=window + periods * T, period=T, wavenumber_scale=k_scale)
            refl = r["reflection_coefficient"]
        except ValueError as e:
            print(f"wave tank: reflection not measured: {e}", flush=True)
    vol = np.asarray(sim.log["volume"], float)
    fig, (ax, ax2, ax3) = plt.subplots(3, 1, figsize=(6.4, 7.5))
    order = np.argsort(xs)
    ax.plot(xs[order], heights[order] / H1, "o-", ms=3, label=f"greenwater Δ = {1000 * spacing:g} mm (first harmonic)")
    ax.plot(xs[order], crest_trough[order] / H, ".", ms=3, color="0.5", label="crest to trough (against H)")
    ax.plot(xs[order], mass_heights[order] / H1, "s--", ms=3, lw=0.8, color="C1", label="from the mass in a strip")
    ax.axhspan(0.95, 1.05, color="0.9", label="±5 %")
    ax.axhline(1.0, color="k", lw=0.8, ls="--", label="target (far field)" if gen else "target (Biesel stroke)")
    ax.axvspan(x_from, x_from + 2 * lam, color="C2", alpha=0.08, label="two wavelengths")
    if gen:
        ax.axvspan(gen["min"][0], gen["max"][0], color="C0", alpha=0.08, label="generating zone")
    zone = case["relaxation_zones"]["absorber"]["min"][0]
    ax.axvline(zone, color="C3", lw=0.8, label="absorbing zone")
    ax.set_ylim(0, 1.5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("first harmonic / target's" if H1 != H else "H / H_target")
    ax.legend(fontsize=7, ncol=2)
    for n, x in ((names[first], xs[first]), (names[last], xs[last])):
        ax2.plot(t, np.asarray(p[n], float) - still, lw=0.8, label=f"x = {x:g} m")
    ax2.axhline(0.5 * H, color="k", lw=0.6, ls=":", label="± H_target / 2")
    ax2.axhline(-0.5 * H, color="k", lw=0.6, ls=":")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("η [m]")
    ax2.legend(fontsize=7)
    ax3.plot(np.asarray(sim.log["time"]), 100 * (vol / sim.initial_volume - 1), lw=0.8)
    ax3.set_xlabel("t [s]")
    ax3.set_ylabel("volume change [%]")
    fig.suptitle(f"Wave tank, {wm['type']}: H = {H:g} m, T = {T:g} s, d = {depth:g} m (λ = {lam:.3g} m)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / f"wave_tank_{wm['type']}{tag_suffix}.png", dpi=130)
    plt.close(fig)
    ledgers = [sim.inlet_ledger(name) for name in sim.inlets]
    return _figures(f"wave tank {wm['type']} Δ={1000 * spacing:g}mm{tag_suffix}", sim, wall, target_height_m=H,
                    target_first_harmonic_height_m=H1,
                    height_deviation_max=float(np.max(np.abs(dev))) if len(dev) else math.nan,
                    height_deviation_mean=float(np.mean(dev)) if len(dev) else math.nan,
                    crest_trough_deviation_mean=float(np.nanmean(crest_trough[span] / H - 1)) if span.any() else math.nan,
                    mass_height_deviation_mean=float(np.mean(mass_dev)) if len(mass_dev) else math.nan,
                    mass_height_deviation_max=float(np.max(np.abs(mass_dev))) if len(mass_dev) else math.nan,
                    # the mean level over the last six periods at the probes of the two wavelengths,
                    # from the water's mass and as the probes read it (above it where the surface loosens)
                    mass_level_mean_m=float(np.mean(mass_levels[level_span])),
                    probe_level_mean_m=float(np.mean([np.mean(np.asarray(p[names[i]], float)[t >= t[-1] - 6 * T])
                                                      for i in np.flatnonzero(level_span)]) - still),
                    phase_speed_m_s=speed, phase_speed_theory_m_s=c,
                    phase_speed_error=speed / c - 1 if np.isfinite(speed) else math.nan,
                    phase_speed_fenton_m_s=c_fenton,
                    phase_speed_error_fenton=speed / c_fenton - 1 if np.isfinite(speed) else math.nan,
                    reflection_coefficient=refl,
                    volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))) if len(vol) else 0.0,
                    heights_m={f"{x:g}": float(h) for x, h in zip(xs, heights)},
                    mass_heights_m={f"{x:g}": float(h) for x, h in zip(xs, mass_heights)},
                    # the inlet's net points (made less removed) against the far field's inflow
                    inlet_net_points=sum(L["created"] - L["removed"] for L in ledgers),
                    inlet_far_field_points=sum(L["far_field_inflow"] for L in ledgers),
                    stopped=stopped, time_reached_s=sim.time)


# ---- irregular waves ---------------------------------------------------------------------------------------
def irregular_waves(out: Path, spacing: float = 0.04, periods: float = 200.0, segment_periods: float = 32.0) -> dict:
    """The JONSWAP sea of cases/irregular_waves_2d for ``periods`` peak periods: at each wave probe
    past the generating zone, H_m0 = 4 sqrt(m0) of the measured record (Welch spectrum, segments of
    ``segment_periods`` Tp, m0 over the components' band 0.5-3 f_p) against the case's Hs and
    against the far field's own realisation at the probe over the same window; the spectral peak;
    the fluid volume. Chart irregular_waves.png (spectra and a stretch of the records)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from greenwater import waves
    from greenwater.wave_analysis import significant_height, spectrum

    case = load("irregular_waves_2d")
    w = case["waves"]
    hs, tp, depth = w["hs"], w["tp"], w["depth"]
    case["resolution"]["spacing"] = spacing
    case["end_time"] = periods * tp
    tag = f"irregular_waves_{1000 * spacing:g}mm_{periods:g}Tp"
    sim = _simulation(case, tag)
    wall, stopped = _run(sim, "irregular waves", output=out / tag)
    t = np.asarray(sim.probes["time"], float)
    omega_p = 2 * math.pi / tp
    kp = waves.wavenumber(omega_p, depth)
    cg = 0.5 * omega_p / kp * (1 + 2 * kp * depth / math.sinh(2 * kp * depth))
    band = (0.5 / tp, 3.0 / tp)
    segment = min(segment_periods * tp, 0.5 * (t[-1] - t[0]))
    still = w["still_water_level"]
    rows, spectra = [], []
    for n, p in zip(sim.wave_probe_names, case["wave_probes"]):
        start = w["ramp"] + p[0] / cg + 5 * tp  # the ramp and the peak's group front have passed
        if t[-1] - start < 4 * tp:
            continue
        e = np.asarray(sim.probes[n], float) - still
        far = np.array([float(sim.far_field.elevation([p[0], 0.0], tt)) for tt in t])
        f, S = spectrum(t, e, start, t[-1], segment)
        ff, Sf = spectrum(t, far, start, t[-1], segment)
        h = significant_height(f, S, band)
        hf = significant_height(ff, Sf, band)
        peak = float(f[np.argmax(np.where((f >= band[0]) & (f <= band[1]), S, 0))])
        rows.append({"x": p[0], "hs": h, "hs_far_field": hf, "peak_hz": peak})
        spectra.append((p[0], f, S, ff, Sf))
    hs_mean = float(np.mean([r["hs"] for r in rows])) if rows else math.nan
    hs_far = float(np.mean([r["hs_far_field"] for r in rows])) if rows else math.nan
    vol = np.asarray(sim.log["volume"], float)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 7.0))
    fa = np.linspace(band[0] * 0.8, band[1], 300)
    ax.plot(fa, 2 * math.pi * waves.spectral_density(2 * math.pi * fa, hs, tp, w["spectrum"], w["gamma"]), "k-", lw=1.2,
            label=f"JONSWAP target (Hs = {hs:g} m)")
    for k, (x, f, S, ff, Sf) in enumerate(spectra[:2]):
        ax.plot(f, S, color=f"C{k}", lw=1, label=f"greenwater x = {x:g} m (Hm0 = {rows[k]['hs']:.4f} m)")
        ax.plot(ff, Sf, color=f"C{k}", lw=0.8, ls="--", label=f"far field at x = {x:g} m (Hm0 = {rows[k]['hs_far_field']:.4f} m)")
    ax.set_xlim(0, band[1] * 1.1)
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("S(f) [m²/Hz]")
    ax.legend(fontsize=7)
    if spectra:
        x0 = spectra[0][0]
        n0 = sim.wave_probe_names[[p[0] for p in case["wave_probes"]].index(x0)]
        show = (t > t[-1] - 20 * tp)
        ax2.plot(t[show], np.asarray(sim.probes[n0], float)[show] - still, lw=0.8, label=f"greenwater x = {x0:g} m")
        ax2.plot(t[show], [float(sim.far_field.elevation([x0, 0.0], tt)) for tt in t[show]], lw=0.8, ls="--",
                 label="far field")
        ax2.set_xlabel("t [s]")
        ax2.set_ylabel("η [m]")
        ax2.legend(fontsize=7)
    fig.suptitle(f"Irregular waves: JONSWAP Hs = {hs:g} m, Tp = {tp:g} s, γ = {w['gamma']:g}, d = {depth:g} m, "
                 f"Δ = {1000 * spacing:g} mm, {periods:g} Tp", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "irregular_waves.png", dpi=130)
    plt.close(fig)
    return _figures(f"irregular waves Δ={1000 * spacing:g}mm {periods:g}Tp", sim, wall, spacing_m=spacing, hs_target_m=hs,
                    hs_m=hs_mean, hs_error=hs_mean / hs - 1, hs_far_field_m=hs_far,
                    hs_error_far_field=hs_mean / hs_far - 1 if hs_far > 0 else math.nan,
                    peak_frequency_error=float(np.mean([r["peak_hz"] for r in rows])) * tp - 1 if rows else math.nan,
                    probes=rows, volume_drift_max=float(np.max(np.abs(vol / sim.initial_volume - 1))) if len(vol) else 0.0,
                    stopped=stopped, time_reached_s=sim.time)


# ---- current through a channel ----------------------------------------------------------------------------
def channel_current(out: Path, spacings=(0.05, 0.025), until: float = 20.0, start: float = 10.0) -> list:
    """A uniform current through cases/channel_current_2d: an inlet feeds it, an open boundary lets it
    go. After ``start`` (s): the volume flux in (the points the inlet made, Delta^2 each, per second)
    and out (the points removed behind the open end) against U h, their imbalance, the free surface's
    mean level at every wave probe against the still level, and the fluid's mean horizontal velocity
    against U at the end. Chart channel_current.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    base = load("channel_current_2d")
    U = float(base["waves"]["velocity"][0])
    h = float(base["waves"]["still_water_level"])
    records, runs = [], []
    for dx in spacings:
        case = copy.deepcopy(base)
        case["resolution"]["spacing"] = dx
        case["end_time"] = until
        tag = f"channel_current_{1000 * dx:g}mm"
        sim = _simulation(case, tag)
        wall, stopped = _run(sim, "channel current", until=until, output=out / tag)
        lt = np.asarray(sim.log["time"], float)
        made = np.asarray(sim.log["created"], float)
        gone = np.asarray(sim.log["removed"], float)
        late = lt > start
        span = lt[-1] - start if len(lt) else 0.0
        flux_in = float(made[late].sum()) * dx ** 2 / span if span > 0 else math.nan
        flux_out = float(gone[late].sum()) * dx ** 2 / span if span > 0 else math.nan
        t = np.asarray(sim.probes["time"], float)
        m = t > start
        levels = np.array([np.nanmean(np.asarray(sim.probes[n], float)[m]) for n in sim.wave_probe_names])
        xs = np.array([w[0] for w in case["wave_probes"]])
        u = sim.velocities
        runs.append((dx, lt, np.cumsum(made) * dx ** 2, np.cumsum(gone) * dx ** 2, xs, levels))
        records.append(_figures(
            f"channel current Δ={1000 * dx:g}mm", sim, wall, spacing_m=dx, flux_target_m2_s=U * h,
            flux_in_m2_s=flux_in, flux_out_m2_s=flux_out,
            flux_imbalance=(flux_in - flux_out) / (U * h) if np.isfinite(flux_in) else math.nan,
            flux_in_error=flux_in / (U * h) - 1 if np.isfinite(flux_in) else math.nan,
            surface_deviation_max_m=float(np.nanmax(np.abs(levels - h))),
            surface_slope=float(np.polyfit(xs, levels, 1)[0]) if np.isfinite(levels).all() else math.nan,
            mean_velocity_error=float(np.mean(u[:, 0]) / U - 1) if len(u) else math.nan,
            volume_drift_max=float(np.max(np.abs(np.asarray(sim.log["volume"], float) / sim.initial_volume - 1))),
            stopped=stopped, time_reached_s=sim.time))
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 6.0))
    for k, (dx, lt, vin, vout, xs, levels) in enumerate(runs):
        ax.plot(lt, vin, color=f"C{k}", label=f"in, Δ = {1000 * dx:g} mm")
        ax.plot(lt, vout, color=f"C{k}", ls="--", label=f"out, Δ = {1000 * dx:g} mm")
        ax2.plot(xs, 1000 * (levels - h), "o-", color=f"C{k}", ms=3, label=f"Δ = {1000 * dx:g} mm")
    ax.plot([0, until], [0, U * h * until], "k:", lw=0.8, label="U h t")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("volume through the boundary [m²]")
    ax.legend(fontsize=7)
    ax2.axhline(0, color="k", lw=0.8)
    ax2.set_ylim(-0.1 * 1000 * h, 0.1 * 1000 * h)
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel(f"mean level - still level after {start:g} s [mm]")
    ax2.legend(fontsize=7)
    fig.suptitle(f"Current through a channel: U = {U:g} m/s, h = {h:g} m, inlet to open boundary", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "channel_current.png", dpi=130)
    plt.close(fig)
    return records


# ---- determinism -------------------------------------------------------------------------------------------
def determinism(out: Path, until: float = 0.1, preconditioner: str | None = None, ratio: int = 20) -> dict:
    """The 2D dam break (a/Δ = ``ratio``) run twice with 2 threads and once with 1: identical probes and
    logs. ``preconditioner`` overrides the case's pressure_solver.preconditioner."""
    import greenwater as gw

    case = load("dam_break_2d")
    case["resolution"]["spacing"] = 0.146 / ratio
    if preconditioner is not None:
        case.setdefault("pressure_solver", {})["preconditioner"] = preconditioner
    results = []
    threads0 = gw.num_threads()
    try:
        for k, threads in enumerate((2, 2, 1)):
            gw.set_num_threads(threads)
            sim = _simulation(case, f"determinism_{k}")
            sim.run(until=until, output=out / f"determinism_{k}", progress=False)
            results.append((sim.probes, {k2: np.asarray(v) for k2, v in sim.log.items()}, sim.positions))
    finally:
        gw.set_num_threads(threads0)
    same = all(np.array_equal(results[0][2], r[2]) and
               all(np.array_equal(results[0][0][k], r[0][k], equal_nan=True) for k in r[0]) and
               all(np.array_equal(results[0][1][k], r[1][k]) for k in r[1])
               for r in results[1:])
    rec = {"case": "determinism", "identical": bool(same), "steps": int(len(results[0][0]["time"]) - 1)}
    print(f"determinism: identical output for 2, 2 and 1 threads: {same}")
    return rec


_CASES = {"still_water": None, "dam_break": None, "lobovsky": None, "cavity": None, "sloshing": None,
          "sudden_stop": None, "wedge": None, "floating_box": None, "sloshing_long_run": None, "wave_tank": None,
          "lng_tank": None, "ritter": None, "channel_current": None, "irregular_waves": None,
          "determinism": None}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="greenwater validate", description="Run the flow-solver validation cases.")
    p.add_argument("case", choices=[*_CASES, "all"])
    p.add_argument("--quick", action="store_true", help="coarse resolutions (what the default tests run)")
    p.add_argument("--output", default="results/validation", help="folder for results and charts")
    p.add_argument("--fine", action="store_true",
                   help="lobovsky: the 3D case also at the thesis's spacing, 5 mm (216 000 points), all three 3D "
                        "spacings until 0.5 s (about 50 min on 2 cores); floating_box: 20, 10 and 5 mm for 10 s "
                        "and the draft error against the spacing (about 12 min)")
    a = p.parse_args(argv)
    out = Path(a.output)
    out.mkdir(parents=True, exist_ok=True)
    names = list(_CASES) if a.case == "all" else [a.case]
    records = []
    for name in names:
        if name == "still_water":
            records.append(still_water(out, 2, spacing=0.05 if a.quick else 0.0125, until=1.0 if a.quick else 2.0))
            records.append(still_water(out, 3, spacing=0.05 if a.quick else 0.025, until=1.0 if a.quick else 2.0))
        elif name == "dam_break":
            records += dam_break(out, ratios=(10, 20) if a.quick else (20, 40, 80))
        elif name == "lobovsky":
            records += lobovsky_resolutions(out, 2, (0.02,) if a.quick else (0.01, 0.005), until=0.6)
            if a.quick:
                records.append(lobovsky(out, 3, spacing=0.03, until=0.45))
            elif a.fine:  # plus 216 000 points at 5 mm: 518 steps in 43 min on 2 cores (AMG)
                records += lobovsky_resolutions(out, 3, (0.02, 0.01, 0.005), until=0.5)
            else:  # 3150 and 27000 points; the second takes about 4 min on 2 cores
                records += lobovsky_resolutions(out, 3, (0.02, 0.01), until=0.6)
        elif name == "cavity":
            records += cavity(out, resolutions=(20,) if a.quick else (50, 100), until=5.0 if a.quick else 30.0)
        elif name == "sloshing":
            if a.quick:  # H = 120 mm only, at 10 mm for three periods
                records += sloshing(out, spacing=0.01, until={"case_h120.json": 4.5}, files=("case_h120.json",))
            else:
                records += sloshing(out)
        elif name == "sudden_stop":
            records.append(sudden_stop(out, spacing=0.01 if a.quick else 0.005))
        elif name == "sloshing_long_run":
            records.append(sloshing_long_run(out, periods=10 if a.quick else 100))
        elif name == "wedge":
            records += wedge_entry(out, spacings=(0.02,) if a.quick else (0.01, 0.005), loads_compared=not a.quick)
        elif name == "floating_box":
            if a.quick:
                records.append(floating_box(out, spacing=0.02, until=3.0))
            elif a.fine:
                runs = [floating_box(out, spacing=dx) for dx in (0.02, 0.01, 0.005)]
                records += runs
                floating_box_convergence(out, runs)
            else:
                records.append(floating_box(out))
        elif name == "wave_tank":
            for file in ("case_inlet.json", "case.json", "case_flap.json", "case_source.json"):
                records.append(wave_tank(out, spacing=0.04, until=12.0, file=file) if a.quick else
                               wave_tank(out, file=file))
        elif name == "lng_tank":  # 10 mm for 30 s, the defaults and appendix J's file; quick: 20 mm, two periods
            if a.quick:
                records.append(lng_tank(out, spacing=0.02, until=6.5))
            else:
                records += [lng_tank(out), lng_tank(out, file="appendix_j.json")]
        elif name == "ritter":  # quick: 20 mm only, the open-boundary check at 20 mm to 1.5 s
            records += (ritter(out, spacings=(0.02,), reflection_spacing=0.02, reflection_until=1.5) if a.quick
                        else ritter(out))
        elif name == "channel_current":  # quick: 50 mm only
            records += channel_current(out, spacings=(0.05,) if a.quick else (0.05, 0.025))
        elif name == "irregular_waves":  # quick: 50 mm, 16 peak periods (the shortest with a record past the group front)
            records.append(irregular_waves(out, spacing=0.05, periods=16.0, segment_periods=8.0) if a.quick else
                           irregular_waves(out))
        elif name == "determinism":
            records.append(determinism(out))
    with open(out / f"summary_{a.case}{'_quick' if a.quick else ''}.json", "w", encoding="utf-8") as f:
        json.dump(records, f, indent=2, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
