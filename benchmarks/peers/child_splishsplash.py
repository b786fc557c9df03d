"""One SPlisHSPlasH run (pysplishsplash 2.19: DFSPH, IISPH, PBF or WCSPH) in its own process.

Started by the harness as ``build/peers/splishsplash/bin/python child_splishsplash.py SPEC.json``
with ``LD_PRELOAD`` set to the system's libGLdispatch (the wheel's bundled copy clashes with the
system's libGLX and the import segfaults otherwise).

The scene is written as JSON from the specification: a 2D simulation (``sim2D``) with the
method's own defaults (nothing of the pressure solver, CFL or viscosity is set), the tank as a box
mesh with Bender et al. 2019 volume maps (SPlisHSPlasH's default boundary handling), and the water
column as a regular fluid block. Two placements are the harness's choices:

* particles: SPlisHSPlasH samples a block on a lattice of pitch 2r starting one diameter inside
  ``start``; the block is given as [-r, W + r] so that the particles sit at r, 3r, ... like every
  other solver's (a column a wide at spacing a/50 holds exactly 50 x 100 particles);
* walls: a first particle row at distance r from the wall mesh starts near twice the rest density
  and explodes, so the mesh is pushed outward by ``wall_push`` r (1.2 by default), which puts the
  wall rows near rest density. The tank the fluid sees is therefore 2.4 r wider and taller.
  The volume map's grid has ``map_cell`` r cells in the plane (4 r: one cubic cell across the
  kernel support) and 2 cells across the slab.

The loop is SPlisHSPlasH's own ``SimulatorBase.run()`` (``initSimulation()`` and a hand-written
``timeStepNoGUI()`` loop segfault: the boundary is initialised in a deferred step that is not
exposed); data are read in the time-step callback from the fields' zero-copy buffers.

Pressure at the sensors, from the fields the methods store (the kernel-weighted average of
``peer_common.Recorder.sensor_pressures``):

* WCSPH: ``pressure`` is in Pa (Tait equation of state).
* IISPH: ``pressure`` is p / rho0 (its accelerations use densities over rho0); p = rho0 * field.
* DFSPH: ``p / rho^2`` and ``p_v / rho^2`` are stored multiplied by dt^2 and dt (warm start);
  both the constant-density and the divergence-free solve apply pressure accelerations in a step,
  so p = rho0 (rho/rho0)^2 (field_p / dt_new^2 + field_v / dt_old), dt_new the step's size for
  the density solve, dt_old the previous one (the divergence solve runs before the CFL update).
* PBF has no pressure (position-based constraint); its sensor series are absent.

SPlisHSPlasH advances the clock by the step size in force at the start of the step, the one it
moves the positions with, so ``TimeManager.getTime()`` is the time of the positions read.
"""

from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_common as pc  # noqa: E402

METHODS = {"wcsph": 0, "pbf": 2, "iisph": 3, "dfsph": 4}
PRESSURE_FIELDS = {"wcsph": "pressure", "iisph": "pressure", "dfsph": "p / rho^2", "pbf": None}

BOX_OBJ = """# unit box, outward-facing triangles (counter-clockwise seen from outside)
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v -0.5 0.5 0.5
v 0.5 0.5 0.5
v -0.5 0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
f 1 2 3
f 3 2 4
f 3 4 5
f 5 4 6
f 5 6 7
f 7 6 8
f 7 8 1
f 1 8 2
f 2 8 4
f 4 8 6
f 7 1 5
f 5 1 3
"""


def scene(spec: dict, work: str) -> dict:
    method = spec["variant_method"]
    r = 0.5 * spec["spacing"]
    W, H = spec["tank"]
    cw, ch = spec["column"]
    push = spec.get("wall_push", 1.2) * r
    lo = -push
    hx, hy = W + push, H + push
    cell = spec.get("map_cell", 4.0) * r
    res = [max(4, int(round((hx - lo) / cell))), max(4, int(round((hy - lo) / cell))), 2]
    obj = os.path.join(work, "tank_box.obj")
    with open(obj, "w", encoding="utf-8") as f:
        f.write(BOX_OBJ)
    config = {
        "sim2D": True, "particleRadius": r, "simulationMethod": METHODS[method],
        "boundaryHandlingMethod": 2, "gravitation": [0.0, -spec["gravity"], 0.0],
        "stopAt": float(spec["end_time"]), "pause": False,
        "enablePartioExport": False, "enableVTKExport": False, "enableStateExport": False,
    }
    config.update(spec.get("solver_settings", {}).get("Configuration", {}))
    material = {"id": "Fluid", "density0": spec["density"]}
    material.update(spec.get("solver_settings", {}).get("Material", {}))
    return {
        "Configuration": config,
        "Materials": [material],
        "RigidBodies": [{
            "geometryFile": obj, "translation": [0.5 * (lo + hx), 0.5 * (lo + hy), 0.0],
            "scale": [hx - lo, hy - lo, 1.0], "rotationAxis": [1, 0, 0], "rotationAngle": 0,
            "isDynamic": False, "isWall": True, "mapInvert": True, "mapThickness": 0.0,
            "mapResolution": res, "color": [0.1, 0.4, 0.6, 1.0],
        }],
        "FluidBlocks": [{"denseMode": 0, "id": "Fluid", "start": [-r, -r, -1.0],
                         "end": [cw + r, ch + r, 1.0], "translation": [0, 0, 0], "scale": [1, 1, 1]}],
    }


def parameters(sph, obj) -> dict:
    """Every scalar parameter of a SPlisHSPlasH ParameterObject, by name (best effort)."""
    out = {}
    try:
        base = sph.Exec.SimulatorBase
        getters = {base.FLOAT: obj.getValueFloat, base.DOUBLE: obj.getValueFloat, base.INT32: obj.getValueInt,
                   base.UINT32: obj.getValueUInt, base.BOOL: obj.getValueBool, base.ENUM: obj.getValueInt,
                   base.STRING: obj.getValueString}
        for i in range(obj.numParameters()):
            g = getters.get(obj.getType(i))
            if g is not None:
                try:
                    out[obj.getName(i)] = g(i)
                except Exception:  # noqa: BLE001 - a parameter without a readable value
                    pass
    except Exception as e:  # noqa: BLE001
        out["_error"] = str(e)
    return out


def main():
    spec = pc.load_spec()
    rec = pc.Recorder(spec)
    work = rec.work
    method = spec["variant_method"]
    sc = scene(spec, work)
    scene_file = os.path.join(work, "scene.json")
    with open(scene_file, "w", encoding="utf-8") as f:
        json.dump(sc, f, indent=1)

    import pysplishsplash as sph

    base = sph.Exec.SimulatorBase()
    base.init(useGui=False, sceneFile=scene_file, outputDir=os.path.join(work, "splishsplash_output"))
    base.setValueFloat(base.STOP_AT, float(spec["end_time"]))
    rho0 = float(spec["density"])
    field = PRESSURE_FIELDS[method]
    want_p = spec["case"] == "lobovsky"
    state = {"steps": 0, "prev_dt": None, "t": 0.0, "stop": False}

    def read(fm, name, n):
        return np.asarray(fm.getFieldBuffer(name))[:n]

    def pressure(fm, n, dt):
        if field is None:
            return None
        f = read(fm, field, n).astype(float)
        if method == "wcsph":
            return f
        if method == "iisph":
            return rho0 * f
        rho_hat = read(fm, "density", n).astype(float) / rho0
        pv = read(fm, "p_v / rho^2", n).astype(float)
        dt_old = state["prev_dt"] if state["prev_dt"] else dt
        return rho0 * rho_hat**2 * (f / dt**2 + pv / dt_old)

    def callback():
        sim = sph.Simulation.getCurrent()
        tm = sph.TimeManager.getCurrent()
        fm = sim.getFluidModel(0)
        state["steps"] += 1
        t = float(tm.getTime())
        dt = float(tm.getTimeStepSize())
        state["t"] = t
        if rec.loop_start is None:
            n = fm.numActiveParticles()
            par = {"simulation": parameters(sph, sim), "time_step": parameters(sph, sim.getTimeStep()),
                   "fluid": parameters(sph, fm), "scene": sc}
            try:
                par["viscosity"] = parameters(sph, fm.getViscosityBase())
            except Exception as e:  # noqa: BLE001 - best effort
                par["viscosity"] = {"_error": str(e)}
            rec.setup_done(n, par,
                           note="set-up includes the volume-map generation and the first step")
            disorder = float(spec.get("disorder", 0.0))
            if disorder:
                # the perturbed start of the stability map: the buffer is the solver's own memory
                x = np.asarray(fm.getFieldBuffer("position"))
                rng = np.random.default_rng(int(spec.get("disorder_seed", 1)))
                x[:n, :2] += (rng.uniform(-disorder, disorder, (n, 2)) * spec["spacing"]).astype(x.dtype)
            rec.start_loop(t, state["steps"])
        if rec.due(t) or t >= spec["end_time"]:
            n = fm.numActiveParticles()
            x = read(fm, "position", n)
            unstable = rec.sample(t, x, pressure(fm, n, dt) if want_p else None)
            if unstable and not state["stop"]:
                # a blown-up run is not worth finishing: stop at the next step's check
                state["stop"] = True
                base.setValueFloat(base.STOP_AT, 1e-9)
        state["prev_dt"] = dt

    base.setTimeStepCB(callback)
    error = None
    try:
        base.run()
    except Exception as e:  # noqa: BLE001 - reported in the record
        error = pc.error_text(e)
    if rec.loop_start is None:
        rec.setup_done(0, note="no time step was taken")
        rec.start_loop(0.0, 0)
    if state["stop"] and error is None:
        error = f"stopped: unstable at t = {rec.first_unstable_time}"
    # the volume maps SPlisHSPlasH caches beside the scene are regenerated on every run anyway
    cache = os.path.join(work, "Cache")
    if os.path.isdir(cache):
        for name in os.listdir(cache):
            try:
                os.remove(os.path.join(cache, name))
            except OSError:
                pass
    rec.finish(state["t"], state["steps"], error, {"solver_version": getattr(sph, "__version__", "2.19")})


if __name__ == "__main__":
    main()
