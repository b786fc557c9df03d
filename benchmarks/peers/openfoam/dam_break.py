#!/usr/bin/env python3
"""2D dam break with OpenFOAM's interFoam: case writer, runner and post-processor.

A water column of width a and height 2a stands in the bottom-left corner of a
tank W a wide and H a high (one cell thick in z, ``empty`` front and back).
Walls left, right and bottom are no-slip; the top is an atmosphere as in the
``multiphase/interFoam/laminar/damBreak`` tutorial (totalPressure,
inletOutlet, pressureInletOutletVelocity).  Fluids, schemes and solver
settings are the tutorial's (Euler, Gauss linear, linearUpwind for U, vanLeer
for alpha, MULES with cAlpha 1), with maxCo = maxAlphaCo = 0.5.

Time is reported in the Martin & Moyce scaling T = t sqrt(2 g / a).  The run
ends at T_end (default 3.2) and writes every dT = 0.05 (writeControl
adjustable, so the write times are hit exactly).  For every written time the
script extracts from alpha.water:

* x_front/a : the largest x of water (alpha >= 0.5) in the bottom row of
  cells, the 0.5 crossing interpolated linearly between the last wet cell
  centre and the next one (a wet cell touching the right wall gives x = W a);
* x_front_any/a : the same, maximised over every row of the mesh;
* h/a : the highest y of water in the column of cells next to the left wall,
  the 0.5 crossing interpolated the same way.

Output: DIR/case (the OpenFOAM case), DIR/logs, DIR/front.csv
(T,t,x_front_over_a,x_front_any_over_a,height_over_a) and DIR/run.json.

Uses only the Python standard library and numpy.  The Debian package of
OpenFOAM v1912 is assumed (``apt-get install openfoam``); its etc/bashrc is
not sourced (it fails on Debian), WM_PROJECT_DIR and FOAM_ETC are set instead.

Example::

    nice -n 10 python benchmarks/peers/openfoam/dam_break.py \\
        --cells-per-a 20 --a 1 --tank-width 4 --tank-height 4 \\
        --end-time-T 3.2 --ranks 1 --output build/peers/openfoam/a1m_20
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

GRAVITY = 9.81
RHO_WATER, NU_WATER = 1000.0, 1.0e-6
RHO_AIR, NU_AIR = 1.0, 1.48e-5
SIGMA = 0.07
WRITE_DT_T = 0.05  # write interval in units of T = t sqrt(2 g / a)

FOAM_ENV = {
    "WM_PROJECT_DIR": "/usr/share/openfoam",
    "FOAM_ETC": "/usr/share/openfoam/etc",
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
}

HEADER = """/*--------------------------------*- C++ -*----------------------------------*\\
  Written by benchmarks/peers/openfoam/dam_break.py
\\*---------------------------------------------------------------------------*/
FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    location    "{loc}";
    object      {obj};
}}
// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

"""


def foam_file(path: Path, cls: str, obj: str, body: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    loc = path.parent.name
    path.write_text(HEADER.format(cls=cls, loc=loc, obj=obj) + body.strip() + "\n\n"
                    "// ************************************************************************* //\n")


# --------------------------------------------------------------------------- case
def write_case(case: Path, n: int, a: float, width: float, height: float,
               end_time: float, write_dt: float, ranks: int) -> tuple[int, int]:
    """Write a complete interFoam case; return (nx, ny)."""
    nx, ny = int(round(width * n)), int(round(height * n))
    lx, ly, dz = width * a, height * a, a / n
    if abs(nx - width * n) > 1e-9 or abs(ny - height * n) > 1e-9:
        raise SystemExit(f"tank {width} x {height} a must be a whole number of cells at "
                         f"{n} cells per a (got {width * n} x {height * n})")
    if case.exists():
        shutil.rmtree(case)

    # ---- mesh: one uniform block, cells numbered x fastest, then y
    foam_file(case / "system/blockMeshDict", "dictionary", "blockMeshDict", f"""
scale   1;

vertices
(
    (0 0 0)
    ({lx!r} 0 0)
    ({lx!r} {ly!r} 0)
    (0 {ly!r} 0)
    (0 0 {dz!r})
    ({lx!r} 0 {dz!r})
    ({lx!r} {ly!r} {dz!r})
    (0 {ly!r} {dz!r})
);

blocks
(
    hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1)
);

edges
(
);

boundary
(
    leftWall
    {{
        type wall;
        faces ((0 4 7 3));
    }}
    rightWall
    {{
        type wall;
        faces ((1 2 6 5));
    }}
    lowerWall
    {{
        type wall;
        faces ((0 1 5 4));
    }}
    atmosphere
    {{
        type patch;
        faces ((3 7 6 2));
    }}
    frontAndBack
    {{
        type empty;
        faces ((0 3 2 1) (4 5 6 7));
    }}
);

mergePatchPairs
(
);
""")

    # ---- initial fields (tutorial boundary conditions)
    walls = ("leftWall", "rightWall", "lowerWall")
    def bc(wall: str, atmos: str) -> str:
        s = "".join(f"    {w}\n    {{\n{wall}    }}\n" for w in walls)
        s += f"    atmosphere\n    {{\n{atmos}    }}\n"
        s += "    frontAndBack\n    {\n        type            empty;\n    }\n"
        return s

    bc_alpha = bc("        type            zeroGradient;\n",
                  "        type            inletOutlet;\n        inletValue      uniform 0;\n"
                  "        value           uniform 0;\n")
    bc_u = bc("        type            noSlip;\n",
              "        type            pressureInletOutletVelocity;\n        value           uniform (0 0 0);\n")
    bc_p = bc("        type            fixedFluxPressure;\n        value           uniform 0;\n",
              "        type            totalPressure;\n        p0              uniform 0;\n")
    foam_file(case / "0/alpha.water", "volScalarField", "alpha.water", f"""
dimensions      [0 0 0 0 0 0 0];

internalField   uniform 0;

boundaryField
{{
{bc_alpha}}}
""")
    foam_file(case / "0/U", "volVectorField", "U", f"""
dimensions      [0 1 -1 0 0 0 0];

internalField   uniform (0 0 0);

boundaryField
{{
{bc_u}}}
""")
    foam_file(case / "0/p_rgh", "volScalarField", "p_rgh", f"""
dimensions      [1 -1 -2 0 0 0 0];

internalField   uniform 0;

boundaryField
{{
{bc_p}}}
""")

    # ---- constant
    foam_file(case / "constant/g", "uniformDimensionedVectorField", "g", f"""
dimensions      [0 1 -2 0 0 0 0];
value           (0 {-GRAVITY!r} 0);
""")
    foam_file(case / "constant/transportProperties", "dictionary", "transportProperties", f"""
phases (water air);

water
{{
    transportModel  Newtonian;
    nu              {NU_WATER!r};
    rho             {RHO_WATER!r};
}}

air
{{
    transportModel  Newtonian;
    nu              {NU_AIR!r};
    rho             {RHO_AIR!r};
}}

sigma            {SIGMA!r};
""")
    foam_file(case / "constant/turbulenceProperties", "dictionary", "turbulenceProperties", """
simulationType  laminar;
""")

    # ---- system
    dt0 = 0.01 * dz / math.sqrt(GRAVITY * a)
    foam_file(case / "system/controlDict", "dictionary", "controlDict", f"""
application     interFoam;

startFrom       startTime;

startTime       0;

stopAt          endTime;

endTime         {end_time!r};

deltaT          {dt0!r};

writeControl    adjustable;

writeInterval   {write_dt!r};

purgeWrite      0;

writeFormat     ascii;

writePrecision  8;

writeCompression off;

timeFormat      general;

timePrecision   10;

runTimeModifiable no;

adjustTimeStep  yes;

maxCo           0.5;
maxAlphaCo      0.5;

maxDeltaT       {write_dt!r};
""")
    foam_file(case / "system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes
{
    default         Euler;
}

gradSchemes
{
    default         Gauss linear;
}

divSchemes
{
    div(rhoPhi,U)  Gauss linearUpwind grad(U);
    div(phi,alpha)  Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}

laplacianSchemes
{
    default         Gauss linear corrected;
}

interpolationSchemes
{
    default         linear;
}

snGradSchemes
{
    default         corrected;
}
""")
    foam_file(case / "system/fvSolution", "dictionary", "fvSolution", """
solvers
{
    "alpha.water.*"
    {
        nAlphaCorr      2;
        nAlphaSubCycles 1;
        cAlpha          1;

        MULESCorr       yes;
        nLimiterIter    5;

        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-8;
        relTol          0;
    }

    "pcorr.*"
    {
        solver          PCG;
        preconditioner  DIC;
        tolerance       1e-5;
        relTol          0;
    }

    p_rgh
    {
        solver          PCG;
        preconditioner  DIC;
        tolerance       1e-07;
        relTol          0.05;
    }

    p_rghFinal
    {
        $p_rgh;
        relTol          0;
    }

    U
    {
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-06;
        relTol          0;
    }
}

PIMPLE
{
    momentumPredictor   no;
    nOuterCorrectors    1;
    nCorrectors         3;
    nNonOrthogonalCorrectors 0;
}

relaxationFactors
{
    equations
    {
        ".*" 1;
    }
}
""")
    # cell centres of the column are at least half a cell inside x = a, y = 2a
    foam_file(case / "system/setFieldsDict", "dictionary", "setFieldsDict", f"""
defaultFieldValues
(
    volScalarFieldValue alpha.water 0
);

regions
(
    boxToCell
    {{
        box (0 0 -1) ({a!r} {2 * a!r} 1);
        fieldValues
        (
            volScalarFieldValue alpha.water 1
        );
    }}
);
""")
    if ranks > 1:
        foam_file(case / "system/decomposeParDict", "dictionary", "decomposeParDict", f"""
numberOfSubdomains {ranks};

method          simple;

coeffs
{{
    n           ({ranks} 1 1);
}}

distributed     no;

roots           ( );
""")
    return nx, ny


# --------------------------------------------------------------------------- running
def run_step(name: str, cmd: list[str], case: Path, logs: Path) -> dict:
    """Run one OpenFOAM utility under /usr/bin/time -v; return wall time and peak RSS."""
    env = dict(os.environ, **FOAM_ENV, PWD=str(case))  # OpenFOAM warns when PWD is not cwd
    log = logs / f"{name}.log"
    tlog = logs / f"{name}.time"
    timer = ["/usr/bin/time", "-v", "-o", str(tlog)] if Path("/usr/bin/time").exists() else []
    print(f"[dam_break] {' '.join(cmd)}  (log {log})", flush=True)
    t0 = time.perf_counter()
    with open(log, "w") as out:
        rc = subprocess.call(timer + cmd, cwd=case, stdout=out, stderr=subprocess.STDOUT, env=env)
    wall = time.perf_counter() - t0
    if rc != 0:
        tail = "".join(log.read_text(errors="replace").splitlines(True)[-30:])
        raise SystemExit(f"{name} failed with exit status {rc} after {wall:.1f} s; "
                         f"last lines of {log}:\n{tail}")
    return {"wall_s": wall, **read_time_file(tlog)}


def read_time_file(tlog: Path) -> dict:
    """User and system CPU seconds (whole process tree) and peak RSS from /usr/bin/time -v."""
    if not tlog.exists():
        return {"user_s": None, "sys_s": None, "peak_rss_kb": None}
    text = tlog.read_text()
    def grab(pattern: str, kind=float):
        m = re.search(pattern, text)
        return kind(m.group(1)) if m else None
    return {"user_s": grab(r"User time \(seconds\):\s*([\d.]+)"),
            "sys_s": grab(r"System time \(seconds\):\s*([\d.]+)"),
            "peak_rss_kb": grab(r"Maximum resident set size \(kbytes\):\s*(\d+)", int)}


def parse_solver_log(log: Path) -> dict:
    text = log.read_text(errors="replace")
    dts = [float(v) for v in re.findall(r"^deltaT = (\S+)", text, re.M)]
    times = re.findall(r"^Time = (\S+)", text, re.M)
    exe = re.findall(r"ExecutionTime = (\S+) s\s+ClockTime = (\S+) s", text)
    build = re.search(r"^Build\s*:\s*(.*)$", text, re.M)
    version = re.search(r"^Build\s*:.*OPENFOAM=(\d+)", text, re.M)
    co = [float(v) for v in re.findall(r"^Courant Number mean: \S+ max: (\S+)", text, re.M)]
    return {
        "steps": len(times),
        "mean_dt_s": float(np.mean(dts)) if dts else None,
        "min_dt_s": float(np.min(dts)) if dts else None,
        "max_dt_s": float(np.max(dts)) if dts else None,
        "max_courant": float(np.max(co)) if co else None,
        "execution_time_s": float(exe[-1][0]) if exe else None,
        "clock_time_s": float(exe[-1][1]) if exe else None,
        "build": build.group(1).strip() if build else None,
        "version": ("v" + version.group(1)) if version else None,
    }


# --------------------------------------------------------------------------- post-processing
def read_internal_scalar(path: Path, ncells: int) -> np.ndarray:
    """internalField of an ASCII volScalarField (uniform or nonuniform List<scalar>)."""
    text = path.read_text()
    m = re.search(r"internalField\s+uniform\s+([^;\s]+)\s*;", text)
    if m:
        return np.full(ncells, float(m.group(1)))
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    if not m:
        raise ValueError(f"{path}: no ASCII internalField found (writeFormat must be ascii)")
    count = int(m.group(1))
    end = text.index(")", m.end())
    values = np.array(text[m.end():end].split(), dtype=float)
    if count != ncells or values.size != ncells:
        raise ValueError(f"{path}: expected {ncells} values, header says {count}, read {values.size}")
    return values


def last_crossing(alpha_line: np.ndarray, spacing: float, length: float) -> float:
    """Largest coordinate where alpha >= 0.5 along a line of cells starting at 0.

    The 0.5 crossing between the last wet cell centre and its dry neighbour is
    interpolated linearly; a wet last cell gives the end of the line.  NaN if
    the line holds no water."""
    wet = np.nonzero(alpha_line >= 0.5)[0]
    if wet.size == 0:
        return float("nan")
    i = int(wet[-1])
    if i == alpha_line.size - 1:
        return length
    a0, a1 = alpha_line[i], alpha_line[i + 1]
    return (i + 0.5) * spacing + (a0 - 0.5) / (a0 - a1) * spacing


def time_dirs(case: Path) -> list[tuple[float, Path]]:
    out = []
    for d in case.iterdir():
        if d.is_dir():
            try:
                out.append((float(d.name), d))
            except ValueError:
                pass
    return sorted(out)


def post_process(case: Path, nx: int, ny: int, a: float, width: float, height: float) -> list[dict]:
    dx, dy = width * a / nx, height * a / ny
    tscale = math.sqrt(2.0 * GRAVITY / a)
    rows = []
    for t, d in time_dirs(case):
        f = d / "alpha.water"
        if not f.exists():
            continue
        alpha = read_internal_scalar(f, nx * ny).reshape(ny, nx)  # [j, i]
        x_bottom = last_crossing(alpha[0], dx, width * a)
        x_any = np.nanmax([last_crossing(alpha[j], dx, width * a) for j in range(ny)])
        h = last_crossing(alpha[:, 0], dy, height * a)
        rows.append({"T": t * tscale, "t": t, "x_front_over_a": x_bottom / a,
                     "x_front_any_over_a": float(x_any) / a, "height_over_a": h / a})
    return rows


def write_csv(path: Path, rows: list[dict]) -> None:
    cols = ["T", "t", "x_front_over_a", "x_front_any_over_a", "height_over_a"]
    with open(path, "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(f"{r['T']:.6f},{r['t']:.8g},{r['x_front_over_a']:.6f},"
                    f"{r['x_front_any_over_a']:.6f},{r['height_over_a']:.6f}\n")


# --------------------------------------------------------------------------- main
def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cells-per-a", type=int, default=20, help="cells per column width a (default 20)")
    p.add_argument("--a", type=float, default=1.0, help="column width a in m (default 1)")
    p.add_argument("--tank-width", type=float, default=4.0, help="tank width in units of a (default 4)")
    p.add_argument("--tank-height", type=float, default=4.0, help="tank height in units of a (default 4)")
    p.add_argument("--end-time-T", type=float, default=3.2,
                   help="end time in units of T = t sqrt(2 g / a) (default 3.2)")
    p.add_argument("--ranks", type=int, default=1, help="MPI ranks (decomposePar method simple)")
    p.add_argument("--output", type=Path, required=True, help="output directory")
    p.add_argument("--post-only", action="store_true",
                   help="only post-process an existing DIR/case (keeps DIR/run.json timings)")
    p.add_argument("--keep-fields", action="store_true",
                   help="keep every written field (default: delete all but alpha.water after post-processing)")
    args = p.parse_args(argv)

    n, a, width, height, ranks = args.cells_per_a, args.a, args.tank_width, args.tank_height, args.ranks
    out = args.output.resolve()
    case, logs = out / "case", out / "logs"
    tscale = math.sqrt(2.0 * GRAVITY / a)
    end_time = args.end_time_T / tscale
    write_dt = WRITE_DT_T / tscale
    nx, ny = int(round(width * n)), int(round(height * n))

    if args.post_only:
        rows = post_process(case, nx, ny, a, width, height)
        write_csv(out / "front.csv", rows)
        print(f"[dam_break] wrote {out / 'front.csv'} ({len(rows)} times)")
        if (out / "run.json").exists():  # add CPU times from the /usr/bin/time logs
            info = json.loads((out / "run.json").read_text())
            for name, step in info.get("steps_detail", {}).items():
                step.update(read_time_file(logs / f"{name}.time"))
            solver = info["steps_detail"].get("interFoam", {})
            info["cpu_loop_s"] = (solver["user_s"] or 0.0) + (solver["sys_s"] or 0.0)
            (out / "run.json").write_text(json.dumps(info, indent=2) + "\n")
        return 0

    out.mkdir(parents=True, exist_ok=True)
    if logs.exists():
        shutil.rmtree(logs)
    logs.mkdir()
    t_start = time.perf_counter()
    write_case(case, n, a, width, height, end_time, write_dt, ranks)
    steps = {"blockMesh": run_step("blockMesh", ["blockMesh"], case, logs),
             "setFields": run_step("setFields", ["setFields"], case, logs)}
    if ranks > 1:
        steps["decomposePar"] = run_step("decomposePar", ["decomposePar", "-force"], case, logs)
        solver_cmd = ["mpirun", "--oversubscribe", "-np", str(ranks), "interFoam", "-parallel"]
    else:
        solver_cmd = ["interFoam"]
    t_setup = time.perf_counter() - t_start
    steps["interFoam"] = run_step("interFoam", solver_cmd, case, logs)
    t_post0 = time.perf_counter()
    if ranks > 1:
        steps["reconstructPar"] = run_step(
            "reconstructPar", ["reconstructPar", "-fields", "(alpha.water)"], case, logs)
    rows = post_process(case, nx, ny, a, width, height)
    write_csv(out / "front.csv", rows)
    t_post = time.perf_counter() - t_post0

    solver = parse_solver_log(logs / "interFoam.log")
    if not args.keep_fields:  # the raw fields are large; alpha.water is enough to redo post-processing
        for _, d in time_dirs(case):
            for f in d.iterdir():
                if f.is_file() and f.name != "alpha.water":
                    f.unlink()
        for proc in case.glob("processor*"):
            shutil.rmtree(proc)
    try:
        pkg = subprocess.run(["dpkg-query", "-W", "-f", "${Version}", "openfoam"],
                             capture_output=True, text=True).stdout.strip()
    except OSError:
        pkg = None
    peaks = [s["peak_rss_kb"] for s in steps.values() if s["peak_rss_kb"] is not None]
    info = {
        "solver": "interFoam",
        "openfoam_version": solver["version"],
        "openfoam_build": solver["build"],
        "debian_package": f"openfoam {pkg}" if pkg else None,
        "command": " ".join([Path(sys.executable).name] + sys.argv),
        "cells_per_a": n, "a_m": a, "tank_width_over_a": width, "tank_height_over_a": height,
        "nx": nx, "ny": ny, "cells": nx * ny, "ranks": ranks,
        "end_time_T": args.end_time_T, "end_time_s": end_time, "write_interval_T": WRITE_DT_T,
        "maxCo": 0.5, "maxAlphaCo": 0.5,
        "steps": solver["steps"], "mean_dt_s": solver["mean_dt_s"],
        "min_dt_s": solver["min_dt_s"], "max_dt_s": solver["max_dt_s"],
        "max_courant": solver["max_courant"],
        "wall_setup_s": t_setup, "wall_loop_s": steps["interFoam"]["wall_s"],
        "wall_postprocess_s": t_post,
        "cpu_loop_s": (steps["interFoam"]["user_s"] or 0.0) + (steps["interFoam"]["sys_s"] or 0.0),
        "interFoam_execution_time_s": solver["execution_time_s"],
        "interFoam_clock_time_s": solver["clock_time_s"],
        "peak_rss_kb": max(peaks) if peaks else None,
        "peak_rss_note": "largest resident set of one process (per MPI rank when ranks > 1), /usr/bin/time -v",
        "cpu_note": "cpu_loop_s: user + system seconds of the solver's process tree (all ranks), /usr/bin/time -v",
        "steps_detail": steps,
        "written_times": len(rows),
        "host": {"machine": platform.machine(), "cpus": os.cpu_count(), "python": platform.python_version()},
    }
    (out / "run.json").write_text(json.dumps(info, indent=2) + "\n")
    print(f"[dam_break] {nx}x{ny} cells, {solver['steps']} steps, set-up {t_setup:.1f} s, "
          f"loop {steps['interFoam']['wall_s']:.1f} s; wrote {out / 'front.csv'} and run.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
