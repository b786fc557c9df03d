"""A simulation: a validated case (appendix J), its geometry and initial fill, the flow solver of
thesis §4.1, probes and output.

    sim = gw.Simulation.from_file("cases/dam_break_2d/case.json")
    sim.run(until=1.0, output="results/dam_break")      # VTU/PVD, probes.csv, log.csv, summary.json
    sim.probes["p0"]                                      # numpy arrays, also during a run
    sim.positions, sim.velocities, sim.pressures         # the current fluid state

or built in a script: ``gw.Simulation(dimensions=2, fluid={...}, resolution={...}, patches={...})``
with the same fields as the JSON file.
"""

from __future__ import annotations

import math
import os
import sys
import time as _time
import warnings

import numpy as np

from greenwater import _core, waves
from greenwater.case import CaseError, load_case, validate_case
from greenwater.bodies import (BODY_COLUMNS, Body, default_centre, fastest_wall_speed, free_body_properties,
                               prescribed_motion, world_vertices)
from greenwater.geometry import build_patch, flood_fill, world_bounds
from greenwater.initial_fill import match_volume
from greenwater.settings import solver_settings

#: Point kinds written to the ``kind`` output field (thesis table 2.1, §3.5).
KINDS = {0: "fluid", 1: "wall", 2: "free_slip_wall", 3: "inlet", 4: "open", 5: "free_surface"}

_LOG_FIELDS = ("time", "dt", "dt_limit", "fluid_points", "boundary_points", "free_surface_points", "iterations", "residual",
               "density_iterations", "solver_status", "volume", "kinetic_energy", "max_speed", "max_divergence", "removed",
               "created")


#: Largest lattice of the initial fill, in cells: a 1 m tank at 0.1 mm in 2D (1e8); beyond it the
#: fill's flags alone take gigabytes and the run could not be stepped on a workstation.
MAX_LATTICE_CELLS = 2e9


def misaligned_wall_offset(solids, points, spacing: float) -> float:
    """The largest |d - Delta/2| / Delta over the fill's points whose distance d to the nearest solid
    patch is below 1.45 Delta: 0 when every wall stands Delta/2 off the lattice, up to 0.95 off a wall
    the lattice is not aligned with (the first layer is then up to 1.5 Delta away, a void behind it)."""
    if not len(points):
        return 0.0
    d = np.full(len(points), np.inf)
    for p in solids:
        d = np.minimum(d, np.asarray(p.closest_points(points, 1.5 * spacing)[2], float))
    near = d < 1.45 * spacing
    return float(np.max(np.abs(d[near] / spacing - 0.5))) if near.any() else 0.0


def _check_lattice(lo, hi, spacing, dtype):
    """Refuses, naming the fields, an initial fill whose lattice cannot be built: coordinates too
    large for the precision, or more cells than MAX_LATTICE_CELLS."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    extent = hi - lo
    reach = float(np.max(np.abs(np.concatenate([lo, hi]))))  # the largest coordinate
    if not (np.all(np.isfinite(extent)) and reach < float(np.finfo(dtype).max) ** 0.5):
        raise CaseError([f"patches: the patches span {lo.tolist()} - {hi.tolist()} m, too large to compute with; "
                         "check the patch coordinates (and translate/scale)"])
    with np.errstate(over="ignore"):
        cells = float(np.prod(np.ceil(extent / spacing)))
    if not cells <= MAX_LATTICE_CELLS:
        raise CaseError([f"resolution.spacing: the patches span {extent.tolist()} m, so the initial fill at spacing "
                         f"{spacing:g} m would need {cells:.3g} lattice cells (at most {MAX_LATTICE_CELLS:.0e}); "
                         "increase resolution.spacing or check the patch coordinates"])
    # the lattice must resolve the spacing at these coordinates in this precision
    if reach * float(np.finfo(dtype).eps) * 16 > spacing:
        raise CaseError([f"resolution.spacing: {spacing:g} m is below what {np.dtype(dtype).name} resolves at the "
                         f"patch coordinates (up to {reach:.3g} m); "
                         'use "precision": "double" or move the geometry nearer the origin'])


class _StopSignals:
    """While a run with checkpoints is going, SIGINT and SIGTERM only set ``received``: the run
    stops after the step in progress, so that its last checkpoint is consistent."""

    def __init__(self):
        import signal
        import threading

        self.received = None
        self._old = {}
        if threading.current_thread() is not threading.main_thread():
            return
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handle)

    def _handle(self, signum, frame):
        import signal

        self.received = signal.Signals(signum).name

    def restore(self):
        import signal

        for sig, old in self._old.items():
            signal.signal(sig, old)


class Simulation:
    """One case, ready to run. See the module docstring."""

    def __init__(self, case: dict | None = None, *, base_dir=".", name: str | None = None,
                 core_settings: dict | None = None, **fields):
        """``core_settings``: settings of ``greenwater._core.SolverSettings`` (by name) applied over
        those the case gives, for studies of the internal settings (greenwater.settings)."""
        raw = dict(case or {})
        raw.update(fields)
        if name is not None:
            raw["name"] = name
        self.case = validate_case(raw, base_dir=base_dir, default_name=raw.get("name", "case"))
        self._setup(core_settings)

    @classmethod
    def from_file(cls, path, core_settings: dict | None = None) -> "Simulation":
        """Reads and validates a JSON case file (errors name the file and the field)."""
        self = cls.__new__(cls)
        self.case = load_case(path)
        try:
            self._setup(core_settings)
        except CaseError as e:  # found at set-up (geometry, fill): name the file too
            raise CaseError(e.errors, source=os.fspath(path)) from None
        return self

    # ---- set-up -----------------------------------------------------------------------------------------
    def _setup(self, core_settings=None):
        c = self.case
        self.dimensions = d = c["dimensions"]
        self.dtype = np.float32 if c["precision"] == "single" else np.float64
        self.name = c["name"]
        self.spacing = c["resolution"]["spacing"]
        patches = []
        for n, spec in c["patches"].items():
            try:
                patches.append(build_patch(n, spec, d, self.dtype))
            except ValueError as e:  # degenerate geometry the core refuses (a zero-length segment, ...)
                raise CaseError([f"patches.{n}: {e}"]) from None
        lo, hi = world_bounds(c)
        if c["domain"]["min"] is not None:
            lo = np.maximum(lo, c["domain"]["min"])
            hi = np.minimum(hi, c["domain"]["max"])
        # The lattice's cell faces line up with the lowest wall or inlet coordinate (a box tank's
        # walls; not an open boundary's, which the fluid does not stand on, e.g. appendix J's tank
        # box around the walls), and the box spans a whole number of cells, so an L x H tank holds
        # (L/Delta)(H/Delta) points.
        wall_lo, _ = world_bounds(c, types=("solid", "inlet"))
        lo = wall_lo - self.spacing * np.ceil((wall_lo - lo) / self.spacing + 2)
        hi = lo + np.ceil((hi - lo) / self.spacing + 2) * self.spacing
        _check_lattice(lo, hi, self.spacing, self.dtype)
        try:
            points, offsets, regions = flood_fill(patches, self.spacing, lo, hi,
                                                  c["fluid"]["flood_points"], d, self.dtype)
        except ValueError as e:
            raise CaseError([f"fluid.flood_points: {e}"]) from None
        if len(points) == 0:
            raise CaseError(["fluid.flood_points: the flood fill produced no fluid points; move the flood points "
                             "into the region the patches enclose or reduce resolution.spacing"])
        self.regions = len(offsets) - 1
        # the region's volume; the fill keeps whole layers (initial_fill.py)
        _, region_volume, _ = match_volume(points, patches, self.spacing, lo, d)
        disorder = c["fluid"]["initial_disorder"]
        if disorder:
            # a perturbed start: each coordinate moved by up to disorder * spacing; the lattice
            # points lie at least spacing / 2 inside the walls, so none leaves the fluid region
            rng = np.random.default_rng(c["fluid"]["disorder_seed"])
            points = (points + rng.uniform(-disorder, disorder, points.shape) * self.spacing).astype(self.dtype)
        #: the initial fill: the region's volume and what the points hold (m^3; m^2 in 2D): whole
        #: layers, up to half a layer off a free surface between lattice faces (initial_fill.py)
        self.fill = {"volume_requested": float(region_volume), "volume_filled": len(points) * self.spacing ** d}
        self.initial_points = len(points)
        solids = [(n, p) for (n, spec), p in zip(c["patches"].items(), patches)
                  if spec["type"] in ("solid", "open", "inlet")]
        walls = [(c["patches"][n]["wall"] == "free_slip", list(c["patches"][n]["wall_velocity"] or [0.0] * d),
                  c["patches"][n]["type"] == "open", c["patches"][n]["type"] == "inlet") for n, _ in solids]
        cls = getattr(_core, f"FluidSolver{d}{'f' if self.dtype == np.float32 else 'd'}")
        # the prescribed bodies' laws, and their fastest wall point over the run for c_S "auto":
        # 20 U for a tank that holds the fluid and moves with it (the flow it drives reaches about
        # 2 U: Mach 0.1, docs/decisions/025-sound-speed-mach-0.1.md), 30 U for a body the fluid is
        # outside of (it enters or crosses the water; docs/decisions/019-free-body-coupling.md)
        laws, self.body_speed, body_sound_speed = {}, 0.0, 0.0
        free = {}
        core_patch = dict(zip(c["patches"], patches))
        entering = []  # the bodies the fluid is outside of
        for bname, b in c["bodies"].items():
            specs = [(c["patches"][p], d) for p in b["patches"]]
            holds = any(bool(core_patch[p].inside(points[:1])[0]) for p in b["patches"])
            factor = 20.0 if holds else 30.0
            if not holds:
                entering.append(bname)
            before = self.body_speed
            if b["free"] is not None:  # moved by its loads (free_body.hpp)
                try:
                    free[bname] = free_body_properties(d, b, specs)
                except ValueError as e:
                    raise CaseError([f"patches.{b['free']}: {e}"]) from None
                # c_S "auto": its initial speed (a body dropped into the water)
                r = np.linalg.norm(world_vertices(specs) - np.asarray(free[bname]["centre"]), axis=1).max()
                w = np.linalg.norm(np.atleast_1d(free[bname]["angular_velocity"]))
                speed = float(np.linalg.norm(free[bname]["velocity"]) + w * r)
                self.body_speed = max(self.body_speed, speed)
                body_sound_speed = max(body_sound_speed, factor * speed)
                continue
            centre = b["centre_of_gravity"] or default_centre(specs).tolist()
            try:
                laws[bname] = (centre, prescribed_motion(d, b, centre, (c["end_time"] or 600.0) + 1.0))
            except ValueError as e:
                raise CaseError([f"patches.{b['source']}: {e}"]) from None
            speed = fastest_wall_speed(laws[bname][1], d, world_vertices(specs), centre, c["end_time"] or 10.0)
            self.body_speed = max(before, speed)
            body_sound_speed = max(body_sound_speed, factor * speed)

        def build(settings):
            try:
                return cls(settings, [p for _, p in solids], walls, points, np.asarray(c["fluid"]["initial_velocity"],
                                                                                   self.dtype))
            except ValueError as e:
                raise CaseError([str(e)]) from None

        core_settings = dict(core_settings or {})
        if (entering and c["free_surface"]["detect"] and c["divergence_damping"]["density_source"] == "auto"
                and "density_source" not in core_settings):
            # "auto" with a body the fluid is outside of: the density-error source as well as the
            # density correction. A body driving into the fluid compresses it, and the source turns
            # that compression into the pressure on the body; the correction alone takes it out
            # without a force: the wedge's speed at 5 mm is 0.69 m/s RMS off the experiment without
            # the source, 0.13 with it (docs/decisions/028-density-source-with-bodies.md)
            core_settings["density_source"] = 0.01
        self._solver = build(solver_settings(c, core_settings))
        if (c["divergence_damping"]["sound_speed"] == "auto" and "sound_speed" not in core_settings
                and body_sound_speed > self._solver.settings.sound_speed):
            # "auto" with moving bodies: c_S = max(20 sqrt(g H), 20 U_tank, 30 U_body) (case.py)
            self._solver = build(solver_settings(c, {**core_settings, "sound_speed": body_sound_speed}))
        # moving bodies: their laws from the case (greenwater.bodies)
        solid_index = {n: i for i, (n, _) in enumerate(solids)}
        #: the case's moving bodies by name (greenwater.bodies.Body)
        self.bodies = {}
        #: the body whose frame the case is solved in (frame "body"), with its law: its walls stay put
        #: and the fluid feels g - a_body(t) (set before every step)
        self.frame_body = None
        for bname, b in c["bodies"].items():
            if bname in free:
                f = free[bname]
                try:
                    index = self._solver.add_free_body(bname, [solid_index[p] for p in b["patches"]], f["mass"],
                                                       f["inertia"], f["centre"], f["velocity"],
                                                       f["angular_velocity"], f["free"], f["added_mass"],
                                                       f["surface_loads"])
                except ValueError as e:
                    raise CaseError([f"patches.{b['free']}: {e}"]) from None
                self.bodies[bname] = Body(self, index, bname, b["patches"], f["centre"], free=f)
                continue
            centre, law = laws[bname]
            try:
                if b["frame"] == "body":  # the walls at rest; loads still summed on them
                    rest = getattr(_core, f"PrescribedMotion{d}")(list(centre))
                    index = self._solver.add_body(bname, [solid_index[p] for p in b["patches"]], rest, list(centre))
                    self.frame_body = (bname, law)
                else:
                    index = self._solver.add_body(bname, [solid_index[p] for p in b["patches"]], law, list(centre))
            except ValueError as e:
                raise CaseError([f"patches.{b['source']}: {e}"]) from None
            self.bodies[bname] = Body(self, index, bname, b["patches"], centre,
                                      frame_law=law if b["frame"] == "body" else None)
        # the far field and the relaxation zones that blend the flow into it (§3.9.4)
        g = float(np.linalg.norm(c["gravity"])) or waves.STANDARD_GRAVITY
        #: the case's far field (a greenwater.waves wave), None without a waves section
        self.far_field = waves.from_case(c["waves"], gravity=g) if c["waves"] else None
        self._solid_index = solid_index
        self.relaxation_zones = {}
        self._zone_index = {}
        for zname, z in c["relaxation_zones"].items():
            target = self.far_field if z["target"] == "waves" else z["target"]
            w = c["waves"] or {}
            level = z["still_water_level"] if z["still_water_level"] is not None else w.get("still_water_level")
            try:
                self.add_relaxation_zone(zname, z["min"], z["max"], z["outer"], target, weighting=z["weighting"],
                                         beta=z["beta"], rate=z["rate"], velocity=z["velocity"], source=z["source"],
                                         still_water_level=level, origin=w.get("origin"),
                                         patch=z["patch"], width=z["width"], elevation=z["elevation"])
            except ValueError as e:
                raise CaseError([f"relaxation_zones.{zname}: {e}"]) from None
        #: the inlets by patch name (§3.9.2): the far field they impose
        self.inlets = {}
        self._inlet_index = {}
        for pname, spec in c["patches"].items():
            if spec["type"] == "inlet":
                w = c["waves"]
                try:
                    self.add_inlet(pname, self.far_field, still_water_level=w["still_water_level"], origin=w["origin"])
                except ValueError as e:
                    raise CaseError([f"patches.{pname}: {e}"]) from None
        #: the internal wavemakers by name (appendix I)
        self.momentum_sources = {}
        for mname, m in c["momentum_sources"].items():
            w = c["waves"]
            try:
                self.add_momentum_source(mname, m["centre"], m["width"], self.far_field,
                                         ramp=m["ramp"] if m["ramp"] is not None else w["ramp"])
            except ValueError as e:
                raise CaseError([f"momentum_sources.{mname}: {e}"]) from None
        # the initial fill settled into the gaps at walls the lattice is not aligned with (fluid.settle)
        #: steps of settling before t = 0, and the largest offset of a near-wall point from Delta/2
        #: (spacings): 0 where every wall stands Delta/2 off the lattice
        self.wall_offset = misaligned_wall_offset([p for _, p in solids], points, self.spacing)
        self.settle_steps = int(c["fluid"]["settle"])
        if self.settle_steps:
            self._solver.settle(self.settle_steps, np.asarray(c["fluid"]["initial_velocity"], self.dtype))
        if self.frame_body is not None:
            # the initial velocity relative to the body; then g - a_body(0)
            u0 = np.asarray(c["fluid"]["initial_velocity"], float) - np.asarray(self.frame_body[1](0.0)["velocity"])
            self._solver.set_fluid_velocity(np.tile(u0, (self.initial_points, 1)).astype(self.dtype))
            self._set_frame_force()
        #: per body, its body_NAME.csv rows (BODY_COLUMNS) at every sample
        self.body_series = {n: [] for n in self.bodies}
        self._probe_body = [None if p is None else next((n for n, b in c["bodies"].items() if p in b["patches"]), None)
                            for p in c["probe_patches"]]
        if c["device"] == "gpu":
            warnings.warn('device "gpu": the flow solver runs on the CPU (OpenMP) in this version; running on the CPU',
                          stacklevel=3)
        # the settings the solver runs with, "auto" resolved (divergence_damping.sound_speed: 20 sqrt(g H))
        self.settings = self._solver.settings
        self.sound_speed = float(self.settings.sound_speed)
        self.probe_names = list(c["probe_names"])
        self.wave_probe_names = list(c["wave_probe_names"])
        self._probe_points = np.asarray(c["probes"], self.dtype).reshape(-1, d)
        self._wave_points = np.asarray(c["wave_probes"], self.dtype).reshape(-1, d)
        self._series = {k: [] for k in ["time", *self.probe_names, *self.wave_probe_names]}
        self.log = {k: [] for k in _LOG_FIELDS}
        self.initial_volume = self._solver.fluid_volume()
        self.output_seconds = 0.0
        self.wall_seconds = 0.0
        self.finished = False
        self._sample()

    def add_relaxation_zone(self, name: str, min=None, max=None, outer: str | None = None, target="still",
                            weighting: str = "exponential", beta: float = 3.5, rate: float | None = None,
                            velocity: bool = True, source: bool = False, still_water_level: float | None = None,
                            origin=None, patch: str | None = None, width: float | None = None,
                            elevation: bool = False) -> None:
        """A relaxation zone (thesis §3.9.4): in the zone the fluid velocity after each momentum step
        becomes alpha u + (1 - alpha) u_target (3.101), alpha from 1 at the inner face to 0 at the
        outer one by ``weighting`` "exponential" (3.102), "spiky" (3.103) or "bell".

        The zone is either the box min-max whose outer face is ``outer`` ("-x", "+x", "-y", "+y",
        "-z", "+z"), or the band within ``width`` (m) of the solid, open or inlet ``patch`` (its
        outer face the patch itself, x_R = 1 - distance / width; min and max, if given, clip it).

        ``target``: "still" (u = 0, an absorbing zone), "outgoing" (only the outflow normal to the
        outer face, in front of an open boundary) or a greenwater.waves wave, evaluated at the case
        point minus (origin, still_water_level) — origin the horizontal coordinates of the wave's
        phase origin [0]. ``rate`` (1/s): a sponge instead, blending by exp(-rate (1 - alpha) dt) each
        step, so that its damping does not depend on the step [None: (3.101) once per step].
        ``source``: also blend the pressure equation's source with 0. ``elevation``: also relax the
        free-surface elevation by (3.101), column by column (width Delta), by mass: a point is added
        on top of a column whose blend asks for more than Delta/2 more, its top point removed for
        Delta/2 less (a Lagrangian surface moves only with its points; stretching a column in place
        would be a density error the volume conservation takes back). The target elevation is the
        wave's, or for "still" 0 at ``still_water_level`` (required then); not with "outgoing".
        ``relaxation_ledger(name)`` counts the points made and removed."""
        from greenwater.case import OUTER_FACES
        d = self.dimensions
        if patch is None:
            if outer not in OUTER_FACES or OUTER_FACES[outer][0] >= d:
                raise ValueError(f"outer must be one of {', '.join(f for f in OUTER_FACES if OUTER_FACES[f][0] < d)}, "
                                 f"got {outer!r}")
            if min is None or max is None:
                raise ValueError("a box zone needs min and max (or give patch and width for a band along a patch)")
            axis, side = OUTER_FACES[outer]
            index, band = -1, 0.0
        else:
            if outer is not None:
                raise ValueError("outer is the patch itself in a band zone; remove outer or patch")
            if patch not in self._solid_index:
                known = ", ".join(n for n in self._solid_index) or "none"
                raise ValueError(f"patch {patch!r} is not a solid, open or inlet patch of the case (these are: {known})")
            if width is None or not (float(width) > 0) or not math.isfinite(float(width)):
                raise ValueError(f"width must be a distance > 0 (m) from the patch, got {width!r}")
            axis, side = 0, 1
            index, band = int(self._solid_index[patch]), float(width)
        field, kind, shift = None, "far_field", [0.0] * d
        if isinstance(target, waves.WaveField):
            field, shift = target._field, self._field_origin(still_water_level, origin)
        elif target == "outgoing":
            kind = "outgoing"
            if elevation:
                raise ValueError("elevation needs a wave or still water as target, not \"outgoing\" (an outgoing "
                                 "zone has no elevation to relax to); remove elevation or change the target")
        elif target != "still":
            raise ValueError(f"target must be \"still\", \"outgoing\" or a greenwater.waves wave, got {target!r}")
        elif elevation:
            if still_water_level is None:
                raise ValueError("elevation with a still target needs still_water_level (the case's vertical "
                                 "coordinate the surface relaxes to)")
            shift = self._field_origin(still_water_level, origin)
        lo = np.full(d, -np.inf) if min is None else np.asarray(min, float).reshape(-1)
        hi = np.full(d, np.inf) if max is None else np.asarray(max, float).reshape(-1)
        if lo.shape != (d,) or hi.shape != (d,):
            raise ValueError(f"min and max must have {d} coordinates")
        k = self._solver.add_relaxation_zone(name, lo.tolist(), hi.tolist(), axis, side, weighting, float(beta), kind,
                                             field, shift, bool(velocity), bool(source), float(rate or 0.0), index, band,
                                             bool(elevation))
        self._zone_index[name] = int(k)
        zone = {"min": None if min is None else lo.tolist(), "max": None if max is None else hi.tolist(),
                "outer": outer, "target": target if isinstance(target, str) else "waves",
                "weighting": weighting, "beta": float(beta), "rate": rate, "elevation": bool(elevation)}
        if patch is not None:
            zone.update(patch=patch, width=band)
        self.relaxation_zones[name] = zone

    def relaxation_ledger(self, name: str) -> dict:
        """The points zone ``name``'s elevation relaxation has made (``created``) and removed so far."""
        if name not in self._zone_index:
            raise ValueError(f"no relaxation zone named {name!r} (zones: {sorted(self._zone_index) or 'none'})")
        L = self._solver.relaxation_ledger(self._zone_index[name])
        return {"created": int(L["created"]), "removed": int(L["removed"])}

    def _field_origin(self, still_water_level, origin) -> list:
        """The case point a far field's origin sits at: (origin's horizontal coordinates [0], the
        still-water level), which relaxation zones and inlets subtract before evaluating it."""
        d = self.dimensions
        if still_water_level is None:
            raise ValueError("a wave target needs still_water_level (the case's vertical coordinate of the "
                             "still-water level)")
        shift = [*(list(np.atleast_1d(origin).astype(float)) if origin is not None else [0.0] * (d - 1)),
                 float(still_water_level)]
        if len(shift) != d:
            raise ValueError(f"origin must have {d - 1} horizontal coordinate(s)")
        return shift

    def add_momentum_source(self, name: str, centre, width: float, wave, ramp: float = 0.0) -> None:
        """Choi & Yoon's internal wavemaker (thesis appendix I): a horizontal momentum source over the
        water column within ``width`` of the line through ``centre`` (a case point) normal to the
        wave's direction, that makes ``wave`` (greenwater.waves Airy, Stokes2 — its first order — or
        Irregular) travelling away on both sides; grown in over ``ramp`` s. Absorb both ends."""
        d = self.dimensions
        comp = waves.momentum_source_components(wave, float(width), float(np.linalg.norm(self.case["gravity"])))
        base = wave.field if isinstance(wave, waves.Ramped) else wave
        angle = float(getattr(base, "direction", 0.0) or 0.0)
        direction = [math.cos(angle), 0.0] if d == 2 else [math.cos(angle), math.sin(angle), 0.0]
        centre = np.asarray(centre, float).reshape(-1)
        if centre.shape != (d,):
            raise ValueError(f"centre must have {d} coordinates")
        self._solver.add_momentum_source(name, centre.tolist(), direction, float(width),
                                         float(np.linalg.norm(self.case["gravity"])), float(ramp or 0.0),
                                         comp["amplitude"], comp["omega"], comp["phase"])
        self.momentum_sources[name] = {"centre": centre.tolist(), "width": float(width), "components": len(comp["omega"])}

    def add_inlet(self, patch: str, target=None, still_water_level: float | None = None, origin=None) -> None:
        """Makes the patch ``patch`` (of type "inlet" in the case) an inlet (thesis §3.9.2) fed by
        ``target``, a greenwater.waves wave or current (None: still water), evaluated at the case point
        minus (origin, still_water_level) as a relaxation zone's target is: its boundary points carry
        the far field's velocity and acceleration, and fluid points enter where the far field flows
        in below its surface (cpp/include/greenwater/solver/inlet.hpp). Call it before the first step."""
        d = self.dimensions
        if patch not in self._solid_index or self.case["patches"][patch]["type"] != "inlet":
            inlets = [n for n, p in self.case["patches"].items() if p["type"] == "inlet"]
            raise ValueError(f"patch {patch!r} is not of type \"inlet\" (inlet patches: {inlets or 'none'})")
        field, shift = None, [0.0] * d
        if target is not None:
            if not isinstance(target, waves.WaveField):
                raise ValueError(f"target must be a greenwater.waves wave or current, or None, got {target!r}")
            field, shift = target._field, self._field_origin(still_water_level, origin)
        self._inlet_index[patch] = int(self._solver.add_inlet(self._solid_index[patch], field, shift))
        self.inlets[patch] = target

    def inlet_ledger(self, patch: str) -> dict:
        """The inlet ``patch``'s ledger (cpp/include/greenwater/solver/inlet.hpp): ``created`` (the
        points it made), ``removed`` (the points removed behind it), ``withheld`` (lane points not made
        while created - removed was a whole point ahead) and ``far_field_inflow`` (the far field's
        flux through its submerged lanes so far, in points). created - removed follows
        far_field_inflow to within a point or two wherever the fluid next to the plane has room."""
        if patch not in self._inlet_index:
            raise ValueError(f"patch {patch!r} is not an inlet (inlets: {sorted(self._inlet_index) or 'none'})")
        L = self._solver.inlet_ledger(self._inlet_index[patch])
        return {"created": int(L["created"]), "removed": int(L["removed"]), "withheld": int(L["withheld"]),
                "far_field_inflow": float(L["flux_points"])}

    # ---- state ------------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self._solver.time

    @property
    def steps(self) -> int:
        return self._solver.steps

    @property
    def points_removed(self) -> int:
        """Fluid points removed since the start (left the domain, behind an open boundary or inlet)."""
        return int(self._solver.total_removed)

    @property
    def points_created(self) -> int:
        """Fluid points the inlets have made since the start."""
        return int(self._solver.total_created)

    def state(self) -> dict:
        """Copies of the last step's points, fluid first then boundary points: position, velocity,
        acceleration, pressure, kind (see KINDS) and fluid_size."""
        return self._solver.state()

    @property
    def positions(self) -> np.ndarray:
        s = self._solver.state()
        return s["position"][: s["fluid_size"]]

    @property
    def velocities(self) -> np.ndarray:
        s = self._solver.state()
        return s["velocity"][: s["fluid_size"]]

    def set_velocities(self, u) -> None:
        """Imposes the fluid points' velocities (shape (fluid points, d), in the order of ``positions``):
        an initial field, or one a coupling imposes. The BDF2 history restarts from it."""
        u = np.ascontiguousarray(u, self.dtype)
        if u.shape != self.positions.shape:
            raise ValueError(f"set_velocities: expected an array of shape {self.positions.shape} "
                             f"(one velocity per fluid point), got {u.shape}")
        self._solver.set_fluid_velocity(u)

    @property
    def pressures(self) -> np.ndarray:
        s = self._solver.state()
        return s["pressure"][: s["fluid_size"]]

    @property
    def probes(self) -> dict:
        """Probe time series sampled every step: "time", pressure probes p0.. [Pa], wave probes w0.. [m]."""
        return {k: np.asarray(v, float) for k, v in self._series.items()}

    def sample_pressure(self, points) -> np.ndarray:
        """Pressure interpolated at arbitrary points (Shepard, eq. 3.4); 0 where no fluid is within h."""
        return self._solver.sample_pressure(np.asarray(points, self.dtype).reshape(-1, self.dimensions))

    def phase_times(self) -> dict:
        t = dict(self._solver.phase_times())
        t["output"] = self.output_seconds
        return t

    def fluid_volume(self) -> float:
        return self._solver.fluid_volume()

    def set_body_force(self, f) -> None:
        """Replaces the body force per unit mass (gravity, m/s^2) from the next step on: a rigid
        tank solved in its own frame takes g - a_tank(t), set from the per-step callback
        (research/tank_frame.py compares that form with the moving walls)."""
        f = np.asarray(f, float).reshape(-1)
        if f.shape != (self.dimensions,) or not np.all(np.isfinite(f)):
            raise ValueError(f"set_body_force: expected {self.dimensions} finite components, got {f.tolist()}")
        self._solver.set_gravity(f.astype(self.dtype))

    def probe_points(self) -> np.ndarray:
        """Where the pressure probes are now: fixed ones where the case puts them, those fixed to a
        moving patch carried by its body from where they were at t = 0."""
        pts = self._probe_points
        if any(b is not None for b in self._probe_body):
            pts = pts.copy()
            for name, body in self.bodies.items():
                rows = [i for i, b in enumerate(self._probe_body) if b == name]
                if rows:
                    pts[rows] = body.to_world(self._probe_points[rows]).astype(self.dtype)
        return pts

    def _sample(self):
        self._series["time"].append(self.time)
        if len(self._probe_points):
            for name, v in zip(self.probe_names, self._solver.sample_pressure(self.probe_points())):
                self._series[name].append(float(v))
        if len(self._wave_points):
            for name, v in zip(self.wave_probe_names, self._solver.wave_elevation(self._wave_points)):
                self._series[name].append(float(v))
        for name, body in self.bodies.items():
            self.body_series[name].append(body.row(self.time))

    def _snapshot(self, writer):
        s = self._solver.state()
        writer.snapshot(self.time, s["position"], {"velocity": s["velocity"], "pressure": s["pressure"],
                                                   "kind": s["kind"].astype(np.int32)})

    # ---- running ----------------------------------------------------------------------------------------
    def _set_frame_force(self):
        """In a body's frame: the body force g - a_body(t) at the step's start."""
        a = np.asarray(self.frame_body[1](self.time)["acceleration"], float)
        self._solver.set_gravity((np.asarray(self.case["gravity"], float) - a).astype(self.dtype))

    def step(self, max_dt: float = math.inf) -> dict:
        """One time step (at most max_dt long); returns the step's log row."""
        t0 = _time.perf_counter()
        if self.frame_body is not None:
            self._set_frame_force()
        row = self._solver.step(max_dt)
        self.wall_seconds += _time.perf_counter() - t0
        self._sample()
        for k in _LOG_FIELDS:
            self.log[k].append(row[k])
        return row

    def run(self, until: float | None = None, output=None, progress: bool | None = None, callback=None,
            max_steps: int | None = None, checkpoint_every: float | None = None) -> dict:
        """Runs to ``until`` (default: the case's end_time), writing results to ``output`` (a folder; None:
        nothing written, or the folder of the checkpoint a restarted simulation came from) as it goes.
        ``callback(sim, row)`` is called after every step. ``checkpoint_every`` (simulated seconds;
        default output.checkpoint_interval) writes checkpoint_NNNNN.npz into ``output``; SIGINT,
        SIGTERM and a collapsed time step write one last checkpoint before stopping. Returns the
        summary (also written to summary.json), whose ``finished`` is False if the run stopped early."""
        from greenwater.output import ResultWriter
        from greenwater.progress import ProgressBar

        end = until if until is not None else self.case["end_time"]
        if end is None:
            raise ValueError("no end time: pass until=... or set end_time in the case")
        if end <= self.time:
            raise ValueError(f"until={end} is not after the current time {self.time}")
        interval = self.case["output"]["interval"]
        every = checkpoint_every if checkpoint_every is not None else self.case["output"]["checkpoint_interval"]
        resume, self._resume = getattr(self, "_resume", None), None
        if output is None and resume is not None:
            output = resume["directory"]
        if every and output is None:
            raise ValueError("checkpoints need a results folder: pass output=...")
        writer = None
        if output is not None:
            writer = ResultWriter(output, self.name, self.dimensions, self.probe_names, self.wave_probe_names)
            if resume is not None:
                writer.resume(resume["writer"])
            else:
                self._snapshot(writer)
        bar = ProgressBar(end, enabled=sys.stderr.isatty() if progress is None else progress, start_time=self.time)
        # the loop's own state: the next output and checkpoint times and the collapsed-step count,
        # continued from a checkpoint (whose intervals a restart may change)
        loop = dict(resume["loop"]) if resume is not None else {"collapsed": 0}
        if loop.get("interval", -1) != interval:
            loop["next_output"] = self.time + interval if interval else math.inf
        loop["interval"] = interval
        if loop.get("every", -1) != every:
            loop["next_checkpoint"] = self.time + every if every else math.inf
        loop["every"] = every
        start_wall, start_steps, error = _time.perf_counter(), self.steps, None
        self.finished = False
        # a run whose adaptive step collapses (points about to collide after a blow-up) stops with an
        # error instead of crawling: 20 steps in a row below 1e-5 of the gravity-wave time of a cell
        g = max(float(np.linalg.norm(self.case["gravity"])), 1e-12)
        tiny = 1e-5 * math.sqrt(self.spacing / g) if g > 1e-9 else 1e-5 * self.spacing
        stop = _StopSignals() if every else None
        try:
            while not self._arrived(end) and (max_steps is None or self.steps - start_steps < max_steps):
                before = self._solver.save_state() if every else None  # for a step that fails midway
                try:
                    row = self.step(max(end - self.time, 1e-9))
                except RuntimeError:  # non-finite values: keep the last consistent state
                    if before is not None:
                        self.checkpoint(writer, loop, before)
                    raise
                loop["collapsed"] = loop["collapsed"] + 1 if row["dt"] < tiny and end - self.time > tiny else 0
                t0 = _time.perf_counter()
                if writer is not None:
                    writer.probes(self.time, [self._series[n][-1] for n in self.probe_names],
                                  [self._series[n][-1] for n in self.wave_probe_names])
                    writer.log({k: row[k] for k in _LOG_FIELDS})
                    for name, body in self.bodies.items():
                        writer.body(name, BODY_COLUMNS[self.dimensions], body.row(self.time))
                    if self.time >= loop["next_output"] - 1e-12:
                        self._snapshot(writer)
                        loop["next_output"] += interval
                if loop["collapsed"] >= 20:
                    if every:
                        self.checkpoint(writer, loop)
                    raise RuntimeError(f"the time step collapsed to {row['dt']:.3g} s at t = {self.time:.4f} s "
                                       "(points about to collide: the flow has become unstable)")
                if self.time >= loop["next_checkpoint"] - 1e-12:
                    self.checkpoint(writer, loop)
                    while loop["next_checkpoint"] <= self.time + 1e-12:
                        loop["next_checkpoint"] += every
                self.output_seconds += _time.perf_counter() - t0
                bar.update(self.time, self.steps, f"it={row['iterations']} N={row['fluid_points']}")
                if callback is not None:
                    callback(self, row)
                if stop is not None and stop.received:
                    self.checkpoint(writer, loop)
                    raise KeyboardInterrupt(f"{stop.received} received: checkpoint written at t = {self.time:.4f} s")
            self.finished = self._arrived(end)
        except BaseException as e:  # keep what was written, say why it stopped, then re-raise
            error = e
            raise
        finally:
            if stop is not None:
                stop.restore()
            bar.close()
            summary = self.summary(_time.perf_counter() - start_wall, self.steps - start_steps, error)
            if writer is not None:
                if self.finished and (not interval or self._last_snapshot_time(writer) < self.time):
                    self._snapshot(writer)
                writer.summary(summary)
                writer.events(self.load_statistics()["events"])
                writer.close()
            self.last_summary = summary
        return summary

    def _arrived(self, end: float) -> bool:
        """At ``end``: within 1e-4 of the last step of it. A last step shortened to land on ``end``
        can stop short by the rounding of a single-precision step (4.5e-10 s of 0.02 s), and a step
        of that size would divide the pressure sources by it."""
        last = self.log["dt"][-1] if self.log["dt"] else 0.0
        return self.time >= end - max(1e-12, 1e-4 * last)

    # ---- checkpoints ------------------------------------------------------------------------------------
    def checkpoint(self, writer, loop: dict | None = None, solver_state: bytes | None = None) -> str:
        """Writes checkpoint_NNNNN.npz into the results folder of ``writer`` (greenwater.checkpoint);
        ``solver_state``: the solver's bytes to store instead of its present state."""
        from greenwater import checkpoint

        meta = {"case": self.case, "series": self._series, "body_series": self.body_series, "log": self.log,
                "writer": writer.state(),
                "loop": dict(loop or {}), "wall_seconds": self.wall_seconds, "output_seconds": self.output_seconds,
                "initial_volume": self.initial_volume}
        state = solver_state if solver_state is not None else self._solver.save_state()
        path = checkpoint.write(writer.path(checkpoint.file_name(self.steps)), state, meta)
        self.last_checkpoint = path
        return path

    @classmethod
    def restart(cls, path, case=None) -> "Simulation":
        """The simulation of a checkpoint file, ready to ``run`` on from it (appending to the results
        folder that holds the checkpoint). ``case``: a case file or dict that replaces the stored one;
        it may differ only in the fields of greenwater.checkpoint.RESTART_FIELDS (CaseError otherwise)."""
        from greenwater import checkpoint

        state, meta = checkpoint.read(path)
        stored = meta["case"]
        if case is None:
            new = stored
        elif isinstance(case, (str, os.PathLike)):
            new = load_case(case)
        else:
            new = validate_case(dict(case), default_name=stored["name"])
        changed = checkpoint.changed_fields(stored, new)
        if changed:
            raise CaseError([f"{k}: differs from the case of the checkpoint {os.fspath(path)}; only "
                             f"{', '.join(checkpoint.RESTART_FIELDS)} may change on restart" for k in changed],
                            source=os.fspath(case) if isinstance(case, (str, os.PathLike)) else None)
        self = cls.__new__(cls)
        self.case = new
        self._setup()
        try:
            self._solver.load_state(state)
        except ValueError as e:
            raise checkpoint.CheckpointError(f"{os.fspath(path)}: {e}") from None
        old_series = meta["series"]
        self._series = {k: list(old_series.get(k, [math.nan] * len(old_series["time"]))) for k in self._series}
        self.log = {k: list(meta["log"][k]) for k in _LOG_FIELDS}
        self.body_series = {k: [list(r) for r in meta.get("body_series", {}).get(k, [])] for k in self.body_series}
        self.wall_seconds, self.output_seconds = meta["wall_seconds"], meta["output_seconds"]
        self.initial_volume = meta["initial_volume"]
        self._resume = {"directory": os.path.dirname(os.path.abspath(os.fspath(path))), "writer": meta["writer"],
                        "loop": meta["loop"]}
        return self

    @staticmethod
    def _last_snapshot_time(writer):
        return writer.snapshots[-1][0] if writer.snapshots else -math.inf

    def motion_period(self) -> float | None:
        """The period of the bodies' motion when it is periodic (an undamped oscillation, the same
        for every body that has one, and no other motion), else None."""
        periods = set()
        for b in self.case["bodies"].values():
            osc = b.get("oscillation")
            if osc is None or osc["damping"] or any(b.get(k) for k in ("velocity", "angular_velocity", "motion")):
                return None
            periods.add(float(osc["period"]))
        return periods.pop() if len(periods) == 1 else None

    def load_statistics(self) -> dict:
        """The pressure impulse per period of every probe (a periodic motion only) after
        statistics.start, and the impact events of every probe and body force component
        (greenwater.statistics)."""
        from greenwater import statistics as st

        start = self.case["statistics"]["start"]
        threshold = self.case["statistics"]["event_threshold"]
        t = np.asarray(self._series["time"], float)
        out = {"start": start, "period": self.motion_period(), "impulse_per_period": {}, "events": []}
        for name in self.probe_names:
            p = np.asarray(self._series[name], float)
            if out["period"]:
                out["impulse_per_period"][name] = {k: v for k, v in st.impulse_per_period(
                    t, p, out["period"], start).items() if k != "impulses"}
            out["events"] += st.events(t, p, threshold, start, name=name)
        cols = BODY_COLUMNS[self.dimensions]
        for name, rows in self.body_series.items():
            if not rows:
                continue
            a = np.asarray(rows, float)
            for c in [c for c in cols if c[0] in "FM"]:
                out["events"] += st.events(a[:, 0], np.abs(a[:, cols.index(c)]), None, start, name=f"{name}.{c}")
        return out

    def summary(self, wall: float, steps: int, error=None) -> dict:
        vol = np.asarray(self.log["volume"], float)
        n = np.asarray(self.log["fluid_points"], float)
        point_steps = float(n[-steps:].sum()) if steps else 0.0
        return {
            "name": self.name, "dimensions": self.dimensions, "spacing": self.spacing,
            "finished": bool(self.finished), "error": None if error is None else f"{type(error).__name__}: {error}",
            "time": self.time, "steps": int(self.steps), "wall_time": wall,
            "points": int(self.initial_points), "fluid_points": int(self._solver.fluid_size),
            "point_steps_per_second": point_steps / wall if wall > 0 else 0.0,
            "wall_seconds_per_simulated_second": wall / self.time if self.time > 0 else None,
            "phase_times": self.phase_times(),
            "fill": dict(self.fill),
            "volume_initial": self.initial_volume, "volume_final": float(vol[-1]) if len(vol) else self.initial_volume,
            "volume_drift": float(vol[-1] / self.initial_volume - 1) if len(vol) else 0.0,
            "volume_drift_max": float(np.max(np.abs(vol / self.initial_volume - 1))) if len(vol) else 0.0,
            "points_removed": int(self._solver.total_removed),
            "points_created": int(self._solver.total_created),
            "inlets": {name: self.inlet_ledger(name) for name in self._inlet_index},
            "krylov_iterations_mean": float(np.mean(self.log["iterations"])) if steps else 0.0,
            "threads": _core.openmp_threads(),
            "sound_speed": float(self.sound_speed),
            "body_speed": float(self.body_speed),  # the bodies' fastest wall point (c_S "auto")
            "settle_steps": int(self.settle_steps),  # fluid.settle: steps of settling before t = 0
            "wall_offset": float(self.wall_offset),  # largest near-wall offset from Delta/2, spacings
            # the fastest point against c_S: above ~1/3 the pressure lags the flow (a faster flow
            # than the auto rule assumes, e.g. a body entering still water: set sound_speed)
            "max_speed_over_sound_speed": (float(np.max(self.log["max_speed"])) / self.sound_speed
                                           if self.sound_speed > 0 and steps else None),
            "bodies": {n: dict(zip(BODY_COLUMNS[self.dimensions], r[-1])) for n, r in self.body_series.items() if r},
            "statistics": {k: v for k, v in self.load_statistics().items() if k != "events"},
        }
