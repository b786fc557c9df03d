"""The peer harness: which solvers exist, how each is installed, the two physical cases, and how
one run is executed as a subprocess and turned into a record. ``run.py`` drives it.

Nothing here is part of the greenwater package, and greenwater does not depend on it. The
harness runs in the Python that greenwater is installed in; every peer runs in a virtual
environment of its own under ``build/peers/<env>/``, made by :func:`install` (idempotent: a
marker file records what was installed, and an import check confirms it still works).

A record (one JSON object, one line of runs.jsonl) holds: solver, variant, case, resolution
label, spacing, particles (or cells), steps, mean dt, set-up and loop wall time, peak memory,
threads, point-steps per second, wall seconds per simulated second, status ("ok", "blew_up",
"crashed", "timeout", "failed_to_install") with the error tail, the time series (dam break: T,
x_front/a, h/a; Lobovsky: t and the two sensors' pressures) and the accuracy measures.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent  # the repository root
ENV_ROOT = ROOT / "build" / "peers"
OPENFOAM_DRIVER = HERE / "openfoam" / "dam_break.py"
THREADS = "2"

# ---------------------------------------------------------------------------------------- peers

# Virtual environments: pip steps run in order; `check` must import in the environment.
ENVS = {
    "splishsplash": {
        "pip": [["pysplishsplash==2.19.0", "numpy"]],
        "check": "import pysplishsplash",
        "what": "SPlisHSPlasH 2.19.0 Python bindings (manylinux wheel)",
    },
    "pysph": {
        # PySPH 1.0b2 is only published as an sdist whose build needs Cython and friends already
        # installed (--no-build-isolation); about 3 minutes of compiling on 2 cores, once (pip
        # caches the built wheel).
        "pip": [["-U", "pip", "setuptools", "wheel"],
                ["cython", "numpy", "mako", "cyarray", "compyle", "pytools", "beaker"],
                ["--no-build-isolation", "pysph==1.0b2"]],
        "check": "import pysph, pysph.solver.application",
        "what": "PySPH 1.0b2 (sdist, compiled)",
    },
}

# Solvers: the child script, the environment (None: this Python) and the method it runs.
SOLVERS = {
    "greenwater": {"child": "child_greenwater.py", "env": None, "method": "ldd",
                   "label": "greenwater (LDD)"},
    "dfsph": {"child": "child_splishsplash.py", "env": "splishsplash", "method": "dfsph",
              "label": "SPlisHSPlasH DFSPH"},
    "iisph": {"child": "child_splishsplash.py", "env": "splishsplash", "method": "iisph",
              "label": "SPlisHSPlasH IISPH"},
    "pbf": {"child": "child_splishsplash.py", "env": "splishsplash", "method": "pbf",
            "label": "SPlisHSPlasH PBF"},
    "wcsph": {"child": "child_splishsplash.py", "env": "splishsplash", "method": "wcsph",
              "label": "SPlisHSPlasH WCSPH"},
    "pysph_wcsph": {"child": "child_pysph.py", "env": "pysph", "method": "wcsph", "label": "PySPH WCSPH"},
    "pysph_edac": {"child": "child_pysph.py", "env": "pysph", "method": "edac", "label": "PySPH EDAC"},
    "interfoam": {"child": None, "env": None, "method": "interfoam", "label": "OpenFOAM interFoam",
                  "cases": ("dam_break",)},
}
ALL_SOLVERS = tuple(SOLVERS)


def env_python(env: str) -> Path:
    return ENV_ROOT / env / "bin" / "python"


def gldispatch() -> str | None:
    """The system's libGLdispatch (Debian libglvnd0), preloaded for pysplishsplash: the wheel's
    bundled copy clashes with the system's libGLX and the import segfaults."""
    try:
        out = subprocess.run(["ldconfig", "-p"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        out = ""
    for line in out.splitlines():
        if "libGLdispatch.so.0" in line and "=>" in line:
            return line.split("=>")[-1].strip()
    for p in ("/lib/x86_64-linux-gnu/libGLdispatch.so.0", "/usr/lib/x86_64-linux-gnu/libGLdispatch.so.0"):
        if os.path.exists(p):
            return p
    return None


def child_env(env: str | None) -> dict:
    e = dict(os.environ)
    e["OMP_NUM_THREADS"] = THREADS
    e["PYTHONUNBUFFERED"] = "1"
    if env is not None:  # a peer's own environment: nothing of ours on its path
        e.pop("PYTHONPATH", None)
    if env == "splishsplash":
        lib = gldispatch()
        if lib:
            e["LD_PRELOAD"] = (lib + " " + e.get("LD_PRELOAD", "")).strip()
    return e


def _tail(text: str, n: int = 3000) -> str:
    return text[-n:] if text else ""


def install(env: str, log=print) -> dict:
    """Makes build/peers/<env>/ and installs the peer into it; returns {"ok", "error", "seconds"}.
    Skips the work when the marker says the same steps were done and the import check passes."""
    spec = ENVS[env]
    where = ENV_ROOT / env
    marker = where / "installed.json"
    py = env_python(env)

    def check() -> tuple[bool, str]:
        if not py.exists():
            return False, f"{py} missing"
        r = subprocess.run([str(py), "-c", spec["check"]], capture_output=True, text=True,
                           env=child_env(env), timeout=300)
        return r.returncode == 0, _tail(r.stdout + r.stderr)

    if marker.exists():
        try:
            done = json.loads(marker.read_text())
        except ValueError:
            done = {}
        if done.get("pip") == spec["pip"]:
            ok, out = check()
            if ok:
                return {"ok": True, "error": None, "seconds": 0.0, "skipped": True}
            log(f"[install] {env}: marker present but the import check failed; reinstalling\n{out}")
    t0 = time.perf_counter()
    log(f"[install] {env}: {spec['what']} into {where}")
    try:
        if not py.exists():
            where.parent.mkdir(parents=True, exist_ok=True)
            r = subprocess.run([sys.executable, "-m", "venv", str(where)], capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError("python -m venv failed:\n" + r.stdout + r.stderr)
        for step in spec["pip"]:
            cmd = ["nice", "-n", "10", str(py), "-m", "pip", "install", "--disable-pip-version-check", *step]
            log("[install]   " + " ".join(cmd[3:]))
            r = subprocess.run(cmd, capture_output=True, text=True, env=child_env(env))
            if r.returncode != 0:
                raise RuntimeError(f"pip install {' '.join(step)} failed (exit {r.returncode}):\n"
                                   + _tail(r.stdout + r.stderr))
        ok, out = check()
        if not ok:
            raise RuntimeError(f"installed, but `{spec['check']}` fails:\n{out}")
    except Exception as e:  # noqa: BLE001 - reported in the results, never hidden
        return {"ok": False, "error": _tail(str(e)), "seconds": time.perf_counter() - t0}
    marker.write_text(json.dumps({"pip": spec["pip"], "what": spec["what"]}, indent=1))
    return {"ok": True, "error": None, "seconds": time.perf_counter() - t0, "skipped": False}


def install_solver(solver: str, log=print) -> dict:
    """Installs what a solver needs (its environment; for greenwater, checks that it imports; for
    interFoam, that the other driver is present)."""
    s = SOLVERS[solver]
    if solver == "greenwater":
        r = subprocess.run([sys.executable, "-c", "import greenwater, greenwater._core"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return {"ok": False, "error": "greenwater does not import in " + sys.executable
                    + " (run `pip install .` in the repository root):\n" + _tail(r.stderr)}
        return {"ok": True, "error": None}
    if solver == "interfoam":
        if not OPENFOAM_DRIVER.exists():
            return {"ok": False, "error": f"{OPENFOAM_DRIVER.relative_to(ROOT)} is not present"}
        return {"ok": True, "error": None}
    return install(s["env"], log)


# ---------------------------------------------------------------------------------------- cases

G = 9.81


def dam_break_case() -> dict:
    """The peers' dam break: column a = 1 m wide, 2a high, in the corner of a closed 4a x 4a
    tank; T = t sqrt(2 g / a) to 3.2, a sample at least every Delta T = 0.02."""
    a = 1.0
    scale = math.sqrt(2 * G / a)
    return {"case": "dam_break", "a": a, "tank": [4 * a, 4 * a], "column": [a, 2 * a], "density": 1000.0,
            "viscosity": 1e-6, "gravity": G, "end_time": 3.2 / scale,
            # samples on a Delta T = 0.01 grid (the first step at or after each grid time): at
            # least one every Delta T = 0.02 wherever a step is shorter than Delta T = 0.01
            "sample_dt": 0.01 / scale,
            "time_scale": scale,
            "resolutions": {"1k": a / 25, "5k": a / 50, "20k": a / 100, "80k": a / 200}}


def lobovsky_case() -> dict:
    """Lobovsky et al. 2014, H = 300 mm, 2D, geometry from cases/lobovsky_2d/case.json: tank,
    column (from the free-surface polyline), density, viscosity and the two wall sensors."""
    path = ROOT / "cases" / "lobovsky_2d" / "case.json"
    with open(path, encoding="utf-8") as f:
        c = json.load(f)
    tank = c["patches"]["tank"]
    assert tank["geometry"] == "box" and tank["min"] == [0.0, 0.0], "expected a box tank from the origin"
    pts = c["patches"]["column"]["points"]
    column = [max(p[0] for p in pts), max(p[1] for p in pts)]
    return {"case": "lobovsky", "a": column[1], "tank": list(tank["max"]), "column": column,
            "density": float(c["fluid"]["density"]), "viscosity": float(c["fluid"]["viscosity"]),
            "gravity": G, "end_time": 0.6, "sample_dt": 5e-5, "sensors": c["probes"],
            "greenwater_case_file": str(path), "resolutions": {"10mm": 0.01, "5mm": 0.005}}


CASES = {"dam_break": dam_break_case, "lobovsky": lobovsky_case}


def resolutions(case: str, quick: bool) -> list:
    c = CASES[case]()
    labels = list(c["resolutions"])
    if case == "dam_break":
        labels = ["5k"] if quick else labels
    elif quick:
        labels = labels[:1]
    return [(lab, c["resolutions"][lab]) for lab in labels]


def variant_label(settings: dict | None) -> str:
    """'default', or the overrides as dotted fields: integration.velocity=1,..."""
    if not settings:
        return "default"
    items = []

    def walk(prefix, d):
        for k in sorted(d):
            v = d[k]
            if isinstance(v, dict):
                walk(f"{prefix}{k}.", v)
            else:
                items.append(f"{prefix}{k}={json.dumps(v)}")

    walk("", settings)
    return ",".join(items)


def run_key(rec: dict) -> tuple:
    return (rec["solver"], rec["variant"], rec["case"], rec["resolution"])


# ---------------------------------------------------------------------------------------- a run

def repository_commit() -> str | None:
    """The repository's HEAD, with "+dirty" when tracked files differ from it (the greenwater
    that runs is the installed build, which may be older or newer: see its parameters)."""
    try:
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=30).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return (head + ("+dirty" if dirty else "")) or None


def _wait(proc: subprocess.Popen, timeout: float):
    """Waits for the child with os.wait4 (its own rusage: peak memory), killing its process group
    after `timeout` s. Returns (exit status, rusage, timed_out)."""
    deadline = time.monotonic() + timeout
    timed_out = False
    while True:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.monotonic() > deadline and not timed_out:
            timed_out = True
            try:
                os.killpg(proc.pid, signal.SIGKILL)  # the child's own group, started by us
            except ProcessLookupError:
                pass
        time.sleep(0.2)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, ru, timed_out


def read_jsonl(path: Path) -> list:
    """The JSON objects of a file written one a line (runs.jsonl, series.jsonl, stability.jsonl);
    a line cut by a kill is left out."""
    rows = []
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                rows.append(json.loads(line))
            except ValueError:
                pass
    return rows


def _read_series(work: Path) -> list:
    return read_jsonl(work / "series.jsonl")


def _read_json(p: Path):
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):
        return None


def execute(solver: str, case: str, res_label: str, spacing: float, out_dir: Path, timeout: float,
            settings: dict | None = None, nice: int = 10, log=print, spec_extra: dict | None = None,
            variant: str | None = None) -> dict:
    """Runs one (solver, case, resolution[, greenwater settings]) and returns its record.
    ``spec_extra``: fields added to the child's specification (a peer's ``solver_settings``, an
    initial ``disorder``); ``variant``: the run's label in place of the settings' (stability.py)."""
    s = SOLVERS[solver]
    c = CASES[case]()
    if variant is None:
        variant = variant_label(settings) if solver == "greenwater" else "default"
    tag = f"{case}_{res_label}_{solver}" + ("" if variant == "default" else f"_{hashlib.sha1(variant.encode()).hexdigest()[:8]}")
    work = out_dir / "work" / tag
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    record = {"solver": solver, "label": s["label"], "variant": variant, "case": case, "resolution": res_label,
              "spacing": spacing, "threads": int(THREADS),
              "started_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"), "work_dir": str(work),
              "repository_commit": repository_commit()}
    if solver == "interfoam":
        return _execute_openfoam(record, c, spacing, work, timeout, nice, log)
    spec = {k: v for k, v in c.items() if k != "resolutions"}
    spec.update(spacing=spacing, work_dir=str(work), variant_method=s["method"], sensor_support=2.0)
    spec.update(spec_extra or {})
    if solver == "greenwater":
        spec["greenwater_settings"] = settings or {}
    (work / "spec.json").write_text(json.dumps(spec, indent=1))
    py = sys.executable if s["env"] is None else str(env_python(s["env"]))
    cmd = [py, str(HERE / s["child"]), str(work / "spec.json")]
    record["command"] = " ".join(cmd)
    record["load_average_before"] = os.getloadavg()[0]  # other work on the machine skews timings
    log(f"[run] {solver} {case} {res_label} ({variant}) timeout {timeout:.0f} s")
    t0 = time.perf_counter()
    with open(work / "child.log", "w") as logf:
        proc = subprocess.Popen(cmd, stdout=logf, stderr=subprocess.STDOUT, cwd=str(work),
                                env=child_env(s["env"]), start_new_session=True,
                                preexec_fn=(lambda: os.nice(nice)) if nice else None)
        code, ru, timed_out = _wait(proc, timeout)
    record["wall_total_s"] = time.perf_counter() - t0
    record["load_average_after"] = os.getloadavg()[0]
    record["exit_code"] = code
    record["peak_memory_tree_mb"] = ru.ru_maxrss / 1024.0
    meta = _read_json(work / "meta.json") or {}
    result = _read_json(work / "result.json")
    rows = _read_series(work)
    log_tail = _tail((work / "child.log").read_text(errors="replace"), 2500)
    record["particles"] = meta.get("particles")
    record["setup_wall_s"] = meta.get("setup_wall_s")
    record["setup_note"] = meta.get("note")
    record["parameters"] = meta.get("parameters")
    unstable_seen = any(r.get("unstable") for r in rows)
    if result:
        record.update({k: result.get(k) for k in ("steps", "mean_dt", "loop_wall_s", "loop_steps", "loop_simulated_s",
                                                  "time_reached", "nan", "left_tank", "first_unstable_time",
                                                  "height_fallbacks", "finished")})
        record["peak_memory_mb"] = result.get("peak_memory_self_mb")
        for k in ("greenwater_summary", "points_removed"):
            if k in result:
                record[k] = result[k]
    else:  # killed or crashed: what the series shows
        record["time_reached"] = rows[-1]["t"] if rows else 0.0
        record["peak_memory_mb"] = None
        record["finished"] = False
    error = (result or {}).get("error")
    if timed_out:
        status = "timeout"
        error = f"killed after {timeout:.0f} s (wall-clock timeout); reached t = {record['time_reached']:.4g} s"
    elif result is None:
        status = "blew_up" if unstable_seen else "crashed"
        error = f"exit code {code} without a result" + (" after the state became unstable" if unstable_seen else "")
    elif result.get("nan") or result.get("left_tank") or result.get("first_unstable_time") is not None:
        status = "blew_up"
    elif error and "time step collapsed" in error:
        status = "blew_up"
    elif error or not result.get("finished") or code != 0:
        status = "crashed"
    else:
        status = "ok"
    record["status"] = status
    record["error_tail"] = None if status == "ok" else _tail((error or "") + "\n--- child log tail ---\n" + log_tail, 3500)
    _derived(record)
    record["series"] = _series(case, c, rows)
    measures(record)
    return record


def _derived(record: dict) -> None:
    n, steps, wall, sim = (record.get("particles"), record.get("loop_steps"), record.get("loop_wall_s"),
                           record.get("loop_simulated_s"))
    record["point_steps_per_s"] = n * steps / wall if n and steps and wall else None
    record["wall_s_per_sim_s"] = wall / sim if wall and sim else None


def _series(case: str, c: dict, rows: list) -> dict:
    if case == "dam_break":
        a, scale = c["a"], c["time_scale"]
        return {"T": [r["t"] * scale for r in rows], "t": [r["t"] for r in rows],
                "x_front_over_a": [r.get("x_front", math.nan) / a for r in rows],
                "x_front_bulk_over_a": [(r.get("x_front_bulk") if r.get("x_front_bulk") is not None else math.nan) / a
                                        for r in rows],
                "height_over_a": [r.get("height", math.nan) / a for r in rows]}
    t, p1, p2 = [], [], []
    for r in rows:
        ps = r.get("pressures")
        if ps is None:
            continue
        t.append(r["t"])
        p1.append(ps[0])
        p2.append(ps[1])
    return {"t": t, "p1": p1, "p2": p2}


# ---------------------------------------------------------------------------------------- OpenFOAM

def _execute_openfoam(record, c, spacing, work, timeout, nice, log) -> dict:
    """The hook to benchmarks/peers/openfoam/dam_break.py (written separately): cells per a from
    the particle spacing (a/50 -> 50), 2 MPI ranks (the 2 cores, as OMP_NUM_THREADS=2 for the
    particle solvers), its DIR/front.csv and DIR/run.json read back into a record."""
    cells_per_a = int(round(c["a"] / spacing))
    ranks = int(os.environ.get("PEERS_OPENFOAM_RANKS", THREADS))
    cmd = [sys.executable, str(OPENFOAM_DRIVER), "--cells-per-a", str(cells_per_a), "--a", str(c["a"]),
           "--tank-width", str(c["tank"][0] / c["a"]), "--tank-height", str(c["tank"][1] / c["a"]),
           "--end-time-T", "3.2", "--ranks", str(ranks), "--output", str(work / "openfoam")]
    record.update(command=" ".join(cmd), cells_per_a=cells_per_a, ranks=ranks, threads=ranks)
    log(f"[run] interfoam dam_break {record['resolution']} ({cells_per_a} cells per a, {ranks} ranks)")
    t0 = time.perf_counter()
    with open(work / "child.log", "w") as logf:
        proc = subprocess.Popen(cmd, stdout=logf, stderr=subprocess.STDOUT, cwd=str(ROOT), env=child_env(None),
                                start_new_session=True, preexec_fn=(lambda: os.nice(nice)) if nice else None)
        code, ru, timed_out = _wait(proc, timeout)
    record["wall_total_s"] = time.perf_counter() - t0
    record["exit_code"] = code
    record["peak_memory_tree_mb"] = ru.ru_maxrss / 1024.0
    record["peak_memory_mb"] = None  # from run.json below: the largest single process under mpirun
    rows = []
    front = work / "openfoam" / "front.csv"
    if front.exists():
        with open(front, newline="") as f:
            for r in csv.DictReader(f):
                try:
                    rows.append({k: float(v) for k, v in r.items()})
                except (TypeError, ValueError):
                    pass
    info = _read_json(work / "openfoam" / "run.json") or {}
    record["openfoam_run"] = info
    record["particles"] = info.get("cells")
    record["steps"] = info.get("steps")
    record["setup_wall_s"] = info.get("wall_setup_s")
    record["loop_wall_s"] = info.get("wall_loop_s")
    if info.get("peak_rss_kb"):
        record["peak_memory_mb"] = info["peak_rss_kb"] / 1024.0  # the largest process (one MPI rank)
    record["time_reached"] = rows[-1]["t"] if rows else 0.0
    record["loop_simulated_s"] = record["time_reached"]
    record["loop_steps"] = record["steps"]
    record["mean_dt"] = info.get("mean_dt_s") or (record["time_reached"] / record["steps"] if record["steps"] else None)
    bad = any(not math.isfinite(r.get("x_front_over_a", math.nan)) for r in rows)
    reached = record["time_reached"] >= c["end_time"] * (1 - 1e-3)
    if timed_out:
        status, err = "timeout", f"killed after {timeout:.0f} s"
    elif code != 0 or not rows:
        status, err = "crashed", f"exit code {code}" + ("" if rows else ", no front.csv")
    elif bad:
        status, err = "blew_up", "non-finite front"
    elif not reached:
        status, err = "crashed", f"stopped at t = {record['time_reached']:.4g} s"
    else:
        status, err = "ok", None
    record["finished"] = reached
    record["status"] = status
    record["error_tail"] = None if status == "ok" else _tail(
        err + "\n--- log tail ---\n" + _tail((work / "child.log").read_text(errors="replace"), 2500), 3500)
    _derived(record)
    record["series"] = {"T": [r.get("T") for r in rows], "t": [r.get("t") for r in rows],
                        "x_front_over_a": [r.get("x_front_over_a") for r in rows],
                        "x_front_any_over_a": [r.get("x_front_any_over_a") for r in rows],
                        "height_over_a": [r.get("height_over_a") for r in rows]}
    measures(record)
    return record


# ---------------------------------------------------------------------------------------- measures

LOBOVSKY_WINDOW = (0.35, 0.6)  # s: the impact and after, as greenwater's own validation


def measures(record: dict) -> None:
    """Accuracy measures, with greenwater's own functions (greenwater.validation): dam break: front
    and height at a few T and the front's RMS against Martin & Moyce (table 2); Lobovsky: peak and
    impulse of sensors 1 and 2 over 0.35-0.6 s, the experiment's (single realisation) figures, and
    the fraction of sensor 2's signal inside the experiment's 2.5-97.5 % band."""
    import numpy as np

    s = record.get("series") or {}
    m = {}
    try:
        from greenwater.validation import compare, reference as ref
    except Exception as e:  # noqa: BLE001
        record["measures"] = {"error": f"greenwater.validation not importable: {e}"}
        return
    try:
        if record["case"] == "dam_break":
            T = np.asarray(s.get("T") or [], float)
            Z = np.asarray(s.get("x_front_over_a") or [], float)
            Hh = np.asarray(s.get("height_over_a") or [], float)
            ok = np.isfinite(T) & np.isfinite(Z)
            T, Z, Hh = T[ok], Z[ok], Hh[ok]
            if len(T):
                m["T_reached"] = float(T[-1])
                m["max_sample_gap_T"] = float(np.max(np.diff(T))) if len(T) > 1 else None
                for Tq in (1.0, 2.0, 2.5, 3.0):
                    key = f"{Tq:g}".replace(".", "_")
                    m[f"x_front_T{key}"] = float(np.interp(Tq, T, Z)) if T[-1] >= Tq else None
                    m[f"height_T{key}"] = float(np.interp(Tq, T, Hh)) if T[-1] >= Tq else None
                m["x_front_final"] = float(Z[-1])
                m["height_final"] = float(Hh[-1])
                Tr, Zr = ref.martin_moyce_surge_front()
                e = compare.surge_front_error(T, Z, Tr, Zr, T_max=3.0)
                m["martin_moyce_rms"] = e["rms"]
                m["martin_moyce_points"] = e["n_points"]
                # against the converged interFoam run at 320^2 cells in this geometry (T = 0.4-2.8,
                # cases/dam_break_2d/reference/README.md)
                from greenwater.validation import cases as validation_cases

                m["converged_front_rms"] = validation_cases.converged_error(T, Z, "interFoam", "front")
                m["converged_height_rms"] = validation_cases.converged_error(T, Hh, "interFoam", "height")
                Zb = np.asarray(s.get("x_front_bulk_over_a") or [], float)
                if len(Zb) == len(ok):
                    Zb = Zb[ok]
                    fin = np.isfinite(Zb)
                    if fin.sum() > 1:
                        m["converged_front_bulk_rms"] = validation_cases.converged_error(T[fin], Zb[fin], "interFoam",
                                                                                         "front")
        else:
            t = np.asarray(s.get("t") or [], float)
            if len(t) > 1 and t[-1] > LOBOVSKY_WINDOW[0]:
                window = (LOBOVSKY_WINDOW[0], min(LOBOVSKY_WINDOW[1], float(t[-1])))
                m["window_s"] = list(window)
                for k, sensor in ((1, 1), (2, 2)):
                    p = np.asarray(s[f"p{k}"], float)
                    st = compare.pressure_peak_and_impulse(t, p, window)
                    te, pe = ref.lobovsky_pressure(sensor)
                    ex = compare.pressure_peak_and_impulse(te, pe, window)
                    m[f"sensor{sensor}_peak_Pa"] = st["peak"]
                    m[f"sensor{sensor}_t_peak_s"] = st["t_peak"]
                    m[f"sensor{sensor}_impulse_Pa_s"] = st["impulse"]
                    m[f"sensor{sensor}_peak_experiment_Pa"] = ex["peak"]
                    m[f"sensor{sensor}_impulse_experiment_Pa_s"] = ex["impulse"]
                tb, _med, lo, hi = ref.lobovsky_sensor2_band()
                grid = np.arange(window[0], window[1], 1e-4)
                grid = grid[(grid >= tb[0]) & (grid <= tb[-1])]
                p2 = np.interp(grid, t, np.asarray(s["p2"], float))
                inside = (p2 >= np.interp(grid, tb, lo)) & (p2 <= np.interp(grid, tb, hi))
                m["sensor2_inside_band_fraction"] = float(np.mean(inside)) if len(grid) else None
            elif record.get("solver") == "pbf":
                m["note"] = "PBF has no pressure field"
    except Exception as e:  # noqa: BLE001 - measures must not lose a record
        m["error"] = f"{type(e).__name__}: {e}"
    record["measures"] = m


def failed_install_record(solver: str, case: str, res_label: str, spacing: float, error: str,
                          settings: dict | None = None) -> dict:
    s = SOLVERS[solver]
    return {"solver": solver, "label": s["label"],
            "variant": variant_label(settings) if solver == "greenwater" else "default",
            "case": case, "resolution": res_label, "spacing": spacing, "threads": int(THREADS),
            "started_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "status": "failed_to_install", "error_tail": _tail(error, 3500), "series": {}, "measures": {}}
