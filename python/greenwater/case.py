"""The case file: a JSON description of one simulation (thesis appendix J) and its validation.

``load_case(path)`` reads a case file and ``validate_case(raw)`` checks a parsed one; both return
a new, normalised dict in which every default is filled in, every vector is a list of floats of
length ``dimensions`` and the mesh files are absolute paths. Every problem found is reported at
once, in one :class:`CaseError`, one line each, every line starting with the dotted path of the
field (``patches.tank.points[3]: expected 2 coordinates (dimensions = 2), got 3``); unknown
fields come with a suggestion, and keys given twice in the file are reported too.

The field names are those of appendix J; the fields the thesis leaves implicit (time step,
free-surface detection, divergence damping, output) are added with the thesis's values.
``d`` is ``dimensions``; lengths are in metres, times in seconds, angles in degrees.

=================================  =============================================================
field                              meaning [default]
=================================  =============================================================
name                               prefix of the output files [the file stem; for case.json its folder]
description                        free text [""]
dimensions                         2 or 3 (required)
precision                          "single" | "double" ["double"]
device                             "cpu" | "auto" | "gpu" ["cpu"]; the flow solver runs on the CPU
                                   (OpenMP) in this version: "gpu" runs there with a warning
gravity                            d-vector, m/s^2 [[0, -9.81] / [0, 0, -9.81]]
end_time                           simulated time to stop at, > 0 [None: the CLI's --until]
fluid.density                      kg/m^3, > 0 (required)
fluid.viscosity                    kinematic, m^2/s, >= 0 (required)
fluid.flood_points                 points the initial fill starts from (required); the thesis's
                                   example spells it ``flood_point`` with one point: accepted
fluid.initial_velocity             d-vector [zeros]
fluid.initial_disorder             random displacement of the initial fill's points, uniform in
                                   [-x, x] spacings per coordinate, 0 <= x <= 0.3 [0]: a perturbed
                                   start for stability studies (benchmarks/peers/stability.py)
fluid.disorder_seed                integer seed of that displacement [1]
fluid.settle                       steps of settling before t = 0, integer >= 0 [0]: the fluid
                                   settles under gravity with its velocity taken away after each
                                   step and the bodies held, into the gaps the lattice leaves at
                                   walls it is not aligned with (summary.json's wall_offset says how
                                   far off Delta/2 the nearest points stand). It calms, not cures,
                                   the flow such gaps start (docs/decisions/021-settling-the-initial-fill.md)
pressure_solver.solver             "cg" | "bicgstab" | "gmres" | "tfqmr" | "qmrcgstab"
                                   ["qmrcgstab"]; the thesis's "qmr" means "tfqmr"
pressure_solver.max_iterations     integer, 1 <= x <= 1e6 [700]
pressure_solver.max_error          relative residual, 0 < x < 1 [1e-6]
pressure_solver.preconditioner     "auto" | "jacobi" | "amg" | "none" ["auto"]; amg: algebraic
                                   multigrid; auto: amg for clouds with a free surface of 1k+
                                   points in 2D, 50k+ in 3D, jacobi otherwise (docs/decisions/010-amg-preconditioner.md,
                                   025-sound-speed-mach-0.1.md, 036-cached-pair-weights-and-a-cheaper-amg-set-up.md)
pressure_solver.positive_stencil   which rows get the §3.6.2 positive-stencil clamp: "auto" | "none" |
                                   "all" | "next_to_dirichlet" ["auto": "all" for a confined flow
                                   (free_surface.detect false; the 50^2 cavity's v profile 0.068 rms
                                   off Ghia against 0.087), "none" with a free surface (the clamp
                                   breaks the rows' exactness for linear fields next to walls:
                                   hydrostatic pressure 1.8 % (2D) / 5.5 % (3D) off in still water)]
pressure_solver.wall_neumann       the walls' Neumann rows: "taylor" (3.59) | "second_order" (the
                                   tangential curvature from a quadratic fit at the parent) ["taylor";
                                   docs/decisions/023-second-order-wall-rows.md]
integration.velocity               1 = BDF1, 2 = BDF2, 3 = BDFA [1; with position 1 symplectic Euler,
                                   which neither grows nor damps free-surface oscillations:
                                   docs/decisions/020-symplectic-time-integration.md]
integration.position               1 = (3.87), 2 = (3.88), or 3 = jerk-corrected, eq. (3.89) [1]
integration.time_step.mode         "adaptive" | "fixed" ["adaptive"]
integration.time_step.fixed        dt, > 0; required with mode "fixed", refused otherwise
integration.time_step.cfl          eps_c of eq. (3.86), > 0 [1.8]
integration.time_step.min_distance Delta_min of eq. (3.100), units of spacing, 0 <= x < 1; 0 turns
                                   the pair bound off (3x fewer steps, impacts resolved too coarsely
                                   in time) [0.4; docs/decisions/001-pbd-velocity-density-source-and-step.md]
integration.time_step.wall_pairs   (3.100) also between fluid and boundary points, true | false [false];
                                   true suits confined flows (the cavity), false impacts
integration.time_step.viscous      explicit viscosity bound dt <= x (1/2)^d Delta^2 / nu, 0 < x <= 1 [0.25]
integration.time_step.max          largest dt, > 0 [None]
integration.time_step.initial      first dt, > 0, <= max [None]
domain.min, domain.max             d-vectors, min < max; points outside are removed; either alone
                                   bounds the domain on its side only [None]
resolution.spacing                 point spacing, > 0 (required)
resolution.compact_radius          neighbour radius, units of spacing, 1 < x <= 5 [2.4]
reordering.iterations              PBD iterations, integer, 0 <= x <= 1000 [7]
reordering.radius                  PBD neighbour radius, units of spacing, > 1 [2.0;
                                   docs/decisions/032-wide-pbd-radius-with-pairs-held-apart.md]
reordering.min_pair_distance       fluid pairs closer than this are pushed apart by the PBD, units of
                                   spacing, 0 <= x < 1; 0 turns it off [0.6; decision 032]
reordering.compression             allowed compression factor, > 0 [1.0]
reordering.velocity                what the PBD correction dx does to a point's velocity: "keep"
                                   (nothing), "take_back" (a correction against the motion removes
                                   that velocity: a drag that grows with resolution) or "projection"
                                   (u += dx/dt, as position-based fluids: spray, late impacts)
                                   ["keep"; docs/decisions/001-pbd-velocity-density-source-and-step.md]
reordering.two_sided               the density constraint also corrects expansion (points pulled
                                   together) where no free surface is within h: quiets a still
                                   tank, slows a dam-break front (measured) [false]
reordering.density_correction      fraction of the density error taken out per step by a global,
                                   position-only correction (a solve on the pressure operator;
                                   moves points, leaves velocity alone), 0 <= x <= 1, or "auto": 1
                                   with a free surface, 0 confined ["auto";
                                   docs/decisions/026-position-only-density-correction.md, 031-density-correction-with-waves.md]
free_surface.detect                false for a confined flow without free surface (all-Neumann pressure
                                   equation, thesis §5.2) [true]
free_surface.threshold             lambda_FS of eq. (3.47), 0 < x < 1 [0.5; see free_surface.cpp]
free_surface.scan_radius           scan-sphere radius R / spacing (section 3.5.2), 0 < x < 1 [0.8]
divergence_damping.lambda_c        eq. (3.70), >= 0 [1.0]
divergence_damping.c_min           eq. (3.70), m/s, >= 0 [0.3]
divergence_damping.lambda_b        eq. (3.75), >= 0 [0.25]; the wall-normal acceleration error is
                                   multiplied by -lambda_b each step: 1 never damps it (the
                                   Lobovsky impact signal flips sign every step and, without the
                                   positive-stencil clamp, blows up)
divergence_damping.wall_layers     no (3.65) source within this distance of a wall, units of spacing,
                                   >= 0 (the damping is anti-damped there, docs/decisions/007-no-damping-source-in-the-wall-band.md) [1]
divergence_damping.density_source  kappa of a density-error source rho kappa (1 - rho_i/rho_rest)/dt^2
                                   away from the free surface (what the PBD leaves of a compression),
                                   >= 0, or "auto": 0 with a free surface (0.01 if
                                   reordering.density_correction is 0 or a body is in the fluid:
                                   the source gives it its load), 0.05 for a confined
                                   flow (free_surface.detect false) ["auto";
                                   docs/decisions/001-pbd-velocity-density-source-and-step.md,
                                   025-sound-speed-mach-0.1.md: the velocity it leaves behind grows
                                   as the step shrinks]
divergence_damping.sound_speed     pressure propagation speed c_S of eq. (3.69), m/s, > 0, or 0
                                   (incompressible) or "auto": 20 sqrt(g H), H the initial fluid
                                   height (0 without gravity), or, when larger, 20 U for a moving
                                   tank that holds the fluid (U its fastest wall point over the
                                   run: the flow it drives reaches about twice its speed, and c_S
                                   stays ten times the flow's, as 20 sqrt(g H) is for a dam
                                   break's 2 sqrt(g H): Mach 0.1, so the rows' compressibility
                                   leaves the flow unchanged,
                                   docs/decisions/025-sound-speed-mach-0.1.md) and 30 U for a body the fluid is outside
                                   of (a free body: its initial speed), whose entry spreads the
                                   wetted surface several times faster than it moves
                                   (docs/decisions/019-free-body-coupling.md). Interior rows become
                                   lap p - (p - p_n)/(c_S dt)^2 = rho lambda_F div u: an impact's
                                   pressure builds over a few steps instead of overshooting
                                   (Lobovsky 2D: impact noise / 2, docs/decisions/012-quasi-compressible-pressure-rows.md). Keep it
                                   above ~10 times the fastest flow speed; where the flow is not
                                   driven by gravity (a body entering still water) set it
                                   (summary.json: max_speed_over_sound_speed) ["auto"]
output.directory                   results folder, relative to the case file [None: the CLI's]
output.interval                    seconds between VTU snapshots, > 0 [None: first and last only]
output.probes_every_step           write probes.csv every step [true]
statistics.start                   s: the load statistics of summary.json (the pressure impulse per
                                   period of a periodic body motion) and events.csv start here [0]
statistics.event_threshold         Pa: a probe's impact event is where its pressure exceeds this
                                   [None: 20 % of the probe's peak] (greenwater/statistics.py)
output.checkpoint_interval         simulated seconds between checkpoints (checkpoint_NNNNN.npz in the
                                   results folder, NNNNN the step; see greenwater.checkpoint) [None]
patches.NAME                       the bounding surfaces; at least one of type "solid" (below)
tank                               appendix J's external open boundaries: {"min", "max"} (d-vectors), a
                                   box whose every face is an open boundary (below) [None]
waves                              the far field relaxation zones and inlets take as target (greenwater.waves):
                                   theory "airy" | "stokes2" | "fenton" (height, period, depth; fenton:
                                   steep waves up to breaking, order [10] Fourier terms) | "irregular" (hs,
                                   tp, depth, spectrum "jonswap" | "pierson_moskowitz" ["jonswap"], gamma
                                   [3.3], components [200], seed [1]) | "current" (velocity, a d-vector);
                                   still_water_level: the case's vertical coordinate of the still-water
                                   level (required); origin: where the phase is counted from, a
                                   horizontal (d-1)-vector or, in 2D, a number [0]; direction and phase
                                   in degrees [0]; stretching "wheeler" | "none" [airy, irregular:
                                   "wheeler"; stokes2: "none"]; return_current: waves only, a uniform
                                   current -M/d under the wave that returns its mean mass transport M
                                   (as in a closed tank; an irregular sea's averaged over 256 peak
                                   periods), so an inlet feeds no net volume [false]; ramp: seconds over which the far field grows from rest by a
                                   half-cosine (a wave switched on at once jolts still water) [0]
relaxation_zones.NAME              a zone in which the fluid velocity is blended with a target by (3.101):
                                   a box, min, max (d-vectors) and outer, the face where the target is
                                   imposed fully ("-x" | "+x" | "-y" | "+y" | "-z" | "+z"); or a band
                                   along a solid, open or inlet patch, patch (its name) and width (m),
                                   x_R = 1 - distance / width, min and max optionally clipping it; target "waves" (the
                                   waves section) | "still" (u = 0: an absorbing zone) | "outgoing"
                                   (normal outflow only, in front of an open boundary); weighting
                                   "exponential" (3.102) | "spiky" (3.103) | "bell" ["exponential"];
                                   beta [3.5]; rate: 1/s, > 0 makes the zone a sponge that blends by
                                   exp(-rate (1 - alpha) dt) each step, its damping independent of the
                                   step (absorbing zones: docs/decisions/024-absorbing-zones.md) [None:
                                   (3.101) once per step]; velocity [true]; source: also blend the
                                   pressure equation's source with 0 [false]; elevation: also relax
                                   the free-surface elevation, by points added on top of a column
                                   and taken from it (Simulation.add_relaxation_zone) [false];
                                   still_water_level: the level a "still" target's elevation relaxes
                                   to [the waves section's]
momentum_sources.NAME              Choi & Yoon's internal wavemaker (appendix I): a horizontal momentum
                                   source over the water column across the line through ``centre``
                                   (a d-point) normal to the waves' direction, of ``width`` m (beta =
                                   20 / w^2), making the waves section's waves (airy, stokes2,
                                   irregular) on both sides; ramp: s [the waves section's ramp]
probes                             pressure probes, list of d-points [[]]
wave_probes                        free-surface elevation along the vertical (last coordinate)
                                   line through each point, list of d-points [[]]
=================================  =============================================================

A patch (``patches.NAME``):

=================  ============================================================================
type               "solid" | "free_surface" | "open" | "inlet" (required); "open": an open boundary
                   (§3.9.3) fluid leaves through: the velocity constant across it, the pressure's
                   Neumann condition (2.30), points behind it removed; no points are created
                   there. "inlet" (§3.9.2): a planar patch through which the waves section's far
                   field flows in: its boundary points carry the far field's velocity and
                   acceleration, points behind it are removed and fluid points are made where the
                   far field enters below its surface (cpp/include/greenwater/solver/inlet.hpp)
geometry           "polyline" (2D) | "triangle" (3D) | "quad" (3D) | "box" | "mesh" (3D) (required)
points             polyline: >= 2 d-points; triangle: 3 points; quad: 4 points
closed             polyline only [true when the first point equals the last]
min, max           box only, d-vectors, min < max (required)
file               mesh only: STL/OBJ path relative to the case file (required, must exist)
scale              mesh only, > 0 [1.0]
translate          d-vector [zeros]
rotate             2D: degrees about the origin; 3D: {"axis": non-zero 3-vector, "angle": degrees}
                   [None]; applied after scale, before translate
wall               solid only: "no_slip" | "free_slip" ["no_slip"]
wall_velocity      solid only: tangential velocity of the surface, the geometry stays put [zeros]
probes             pressure probes fixed to the patch, world coordinates at t = 0 [[]]; named
                   NAME.p0, NAME.p1, ... after the fixed probes, and moving with the patch
body               solid only: the name of the rigid body the patch belongs to [the patch's own
                   name when it has a motion]; patches of one body move together, and one of
                   them gives the motion
centre_of_gravity  the body's reference point at t = 0, d-vector: rotations turn about it and
                   its moment refers to it [the centre of the body's patches' bounding box]
velocity           appendix J: [[t, [u, v(, w)]], ...], m/s, linear in time between rows (the
                   first and last rows held outside them); the displacement is its integral
angular_velocity   [[t, omega], ...] (2D: rad/s about z; 3D: [wx, wy, wz] rad/s), likewise
oscillation        appendix J: {"period": s (required), "direction": d-vector, its magnitude the
                   translation amplitude in m [zeros], "axis": 2D degrees / 3D vector whose
                   magnitude is the rotation amplitude in degrees [0], "damping": 1/s [0]}:
                   displacement direction e^(-damping t) sin(2 pi t / period), likewise the angle
motion             a motion table, {"file": CSV path relative to the case file, "angles":
                   "degrees" | "radians" ["degrees"]}: columns time, the displacement of the
                   reference point (d columns) and optionally the angle (2D: 1 column about z;
                   3D: 3 columns of a rotation vector); a header line is allowed; values are
                   taken relative to those at t = 0 and interpolated by cubic Hermite splines
wavemaker          a piston or flap wavemaker (appendix H) moved to make regular waves of a height
                   and period far from it, its stroke from Biesel's transfer function
                   (greenwater.waves.piston_stroke, flap_stroke): {"type": "piston" | "flap",
                   "height": m, "period": s, "depth": the water depth, m (all required), "ramp":
                   periods over which the stroke grows from 0 [2], "direction": degrees from +x
                   (3D) [0], "hinge": the flap's hinge point, a d-point on the floor (flap:
                   required)}; the piston moves along the direction, the flap's top along it first
=================  ============================================================================

frame              the frame the body's case is solved in: "inertial" (its walls move) | "body"
                   (a container that only translates: its walls stay put and the fluid feels
                   the body force g - a_body(t), so no geometry moves; VTU positions and velocities
                   are then relative to the body) ["inertial"]

The motions of one body add up (displacements add, rotations compose). Python's
``Simulation.bodies[NAME].set_motion(callable)`` gives any other law.

The top-level ``tank`` (appendix J: "external open boundaries") is the box min-max (d-vectors,
required) as an open patch: fluid leaves through every face of it (patch type "open"). It joins
the patches as ``tank``, or as ``open_tank`` where a patch is already called ``tank`` (appendix
J's LNG case names its walls so).
"""

from __future__ import annotations

import difflib
import json
import math
import numbers
import operator
import os

from greenwater.settings import case_default

__all__ = ["CASE_DEFAULTS", "CaseError", "load_case", "validate_case"]

REQUIRED = object()  # marks a field that has no default

# Section -> field -> default; None means "absent"; "zeros"/"gravity" depend on `dimensions`.
# The numerical fields' defaults are the core's (settings.case_default reads _core.SolverSettings).
_N = case_default
CASE_DEFAULTS = {
    "": {"name": None, "description": "", "dimensions": REQUIRED, "precision": "double", "device": "cpu",
         "gravity": "gravity", "end_time": None},
    "fluid": {"density": REQUIRED, "viscosity": REQUIRED, "flood_points": REQUIRED, "initial_velocity": "zeros",
              "initial_disorder": 0.0, "disorder_seed": 1, "settle": 0},
    "pressure_solver": {k: _N("pressure_solver", k) for k in
                        ("solver", "max_iterations", "max_error", "preconditioner", "positive_stencil",
                         "wall_neumann")},
    "integration": {k: _N("integration", k) for k in ("velocity", "position")},
    "integration.time_step": {k: _N("integration", "time_step", k) for k in
                              ("mode", "fixed", "cfl", "min_distance", "wall_pairs", "max", "initial", "viscous")},
    "domain": {"min": None, "max": None},
    "resolution": {"spacing": REQUIRED, "compact_radius": _N("resolution", "compact_radius")},
    "reordering": {k: _N("reordering", k) for k in ("iterations", "radius", "min_pair_distance", "compression", "velocity", "two_sided",
                                                              "density_correction")},
    "free_surface": {k: _N("free_surface", k) for k in ("detect", "threshold", "scan_radius")},
    "divergence_damping": {k: _N("divergence_damping", k) for k in
                           ("lambda_c", "c_min", "lambda_b", "wall_layers", "density_source", "sound_speed")},
    "output": {"directory": None, "interval": None, "probes_every_step": True, "checkpoint_interval": None},
    "statistics": {"start": 0.0, "event_threshold": None},
    "patch": {"type": REQUIRED, "geometry": REQUIRED, "translate": "zeros", "rotate": None,
              "wall": "no_slip", "wall_velocity": "zeros", "probes": [], "body": None,
              "centre_of_gravity": None, "velocity": None, "angular_velocity": None, "oscillation": None,
              "motion": None, "wavemaker": None, "frame": "inertial", "mass": None, "density": None, "inertia": None,
              "initial_velocity": None, "initial_angular_velocity": None, "degrees_of_freedom": None,
              "added_mass": "auto", "loads": "surface"},
    "waves": {"theory": REQUIRED, "still_water_level": REQUIRED, "origin": None, "height": None, "period": None,
              "depth": None, "direction": 0.0, "phase": 0.0, "stretching": None, "hs": None, "tp": None,
              "spectrum": "jonswap", "gamma": 3.3, "components": 200, "seed": 1, "velocity": None, "order": 10,
              "return_current": False, "ramp": 0.0},
    "momentum_source": {"centre": REQUIRED, "width": REQUIRED, "ramp": None},
    "tank": {"min": REQUIRED, "max": REQUIRED},
    "relaxation_zone": {"min": None, "max": None, "outer": None, "patch": None, "width": None, "target": REQUIRED,
                        "weighting": "exponential", "beta": 3.5, "rate": None, "velocity": True, "source": False,
                        "elevation": False, "still_water_level": None},
}

#: Largest magnitude of a vector component (a coordinate in m, a velocity, gravity): beyond it the
#: geometry's arithmetic overflows in single precision squares.
VECTOR_LIMIT = 1e9

SOLVERS = ("cg", "bicgstab", "gmres", "tfqmr", "qmrcgstab")
SOLVER_ALIASES = {"qmr": "tfqmr"}
GEOMETRIES = {"polyline": (2,), "triangle": (3,), "quad": (3,), "box": (2, 3), "mesh": (3,)}
_GEOMETRY_FIELDS = {"polyline": ("points", "closed"), "triangle": ("points",), "quad": ("points",),
                    "box": ("min", "max"), "mesh": ("file", "scale")}
_POINT_COUNTS = {"triangle": 3, "quad": 4}
#: The patch fields that move a body.
MOTION_FIELDS = ("velocity", "angular_velocity", "oscillation", "motion", "wavemaker")
#: The patch fields of a free body (moved by its loads, greenwater/solver/free_body.hpp).
FREE_FIELDS = ("mass", "density", "inertia", "initial_velocity", "initial_angular_velocity", "degrees_of_freedom",
               "added_mass", "loads")
#: The names of the degrees of freedom, translations then rotations.
DEGREES_OF_FREEDOM = {2: ("x", "y", "rz"), 3: ("x", "y", "z", "rx", "ry", "rz")}
_UNSUPPORTED = {
    "lambda_v": "removed: the wall-normal velocity feedback (3.74) was measured no better than (3.75) with lambda_b alone; delete the field",
    "take_back": 'replaced by reordering.velocity: "keep" (the default), "take_back" (what true meant) or "projection"',
}
_SECTIONS = ("fluid", "pressure_solver", "integration", "domain", "resolution", "reordering",
             "free_surface", "divergence_damping", "output", "statistics")
_TOP_FIELDS = (*CASE_DEFAULTS[""], *_SECTIONS, "patches", "tank", "probes", "wave_probes", "waves",
               "relaxation_zones", "momentum_sources")
#: waves.theory -> the fields it needs
WAVE_THEORIES = {"airy": ("height", "period", "depth"), "stokes2": ("height", "period", "depth"),
                 "fenton": ("height", "period", "depth"),
                 "irregular": ("hs", "tp", "depth"), "current": ("velocity",)}
#: relaxation_zones.NAME.outer -> (axis, side)
OUTER_FACES = {"-x": (0, -1), "+x": (0, 1), "-y": (1, -1), "+y": (1, 1), "-z": (2, -1), "+z": (2, 1)}


class CaseError(ValueError):
    """An invalid case; ``errors`` lists the problems, each starting with the field's dotted path."""

    def __init__(self, errors, source=None):
        self.errors = list(errors)
        self.source = source
        prefix = f"{source}: " if source else ""
        super().__init__("\n".join(prefix + e for e in self.errors))


class _Object(dict):
    """A JSON object that remembers the keys it was given more than once."""

    duplicates: tuple = ()


def _object_pairs(pairs):
    obj = _Object(pairs)
    seen = set()
    obj.duplicates = tuple(k for k, _ in pairs if k in seen or seen.add(k))
    return obj


def load_case(path) -> dict:
    """Reads and validates the case file at ``path``; raises :class:`CaseError` naming the file."""
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            raw = json.load(f, object_pairs_hook=_object_pairs)
    except json.JSONDecodeError as e:
        raise CaseError([f"line {e.lineno}, column {e.colno}: invalid JSON: {e.msg}"], source=path) from None
    except UnicodeDecodeError:
        raise CaseError(["cannot read the case file: it is not UTF-8 text"], source=path) from None
    except OSError as e:
        raise CaseError([f"cannot read the case file: {e.strerror}"], source=path) from None
    stem = os.path.splitext(os.path.basename(path))[0]
    if stem == "case":  # cases/<name>/case.json: the folder names the case
        stem = os.path.basename(os.path.dirname(os.path.abspath(path))) or stem
    try:
        return validate_case(raw, base_dir=os.path.dirname(os.path.abspath(path)), default_name=stem)
    except CaseError as e:
        raise CaseError(e.errors, source=path) from None


def validate_case(raw: dict, base_dir=".", default_name="case") -> dict:
    """Checks a parsed case and returns a new dict with every default filled in (module docstring)."""
    v = _Validator(os.path.abspath(os.fspath(base_dir)))
    case = v.case(raw, default_name)
    if v.errors:
        raise CaseError(v.errors)
    return case


def _is_number(x):
    return isinstance(x, numbers.Real) and not isinstance(x, bool)


def _show(x, limit=60):
    """``x`` as it would read in the case file, shortened."""
    try:
        text = json.dumps(x)
    except (TypeError, ValueError):
        text = repr(x)
    return text if len(text) <= limit else text[: limit - 3] + "..."


class _Validator:
    """Walks a raw case, collecting errors; each check returns the normalised value or None."""

    def __init__(self, base_dir):
        self.base_dir = base_dir
        self.errors = []
        self.d = None

    def error(self, path, message):
        self.errors.append(f"{path or '(top level)'}: {message}")

    # ---- generic checks -------------------------------------------------------------------------
    def obj(self, path, value, fields, unsupported=()):
        """``value`` as a dict (None if it is not one), with unknown, duplicated and unsupported keys reported."""
        if not isinstance(value, dict):
            self.error(path, f"expected an object {{...}}, got {_show(value)}")
            return None
        prefix = f"{path}." if path else ""
        for key in getattr(value, "duplicates", ()):
            self.error(prefix + key, "given more than once; keep one")
        for key in value:
            if key in unsupported:
                self.error(prefix + key, _UNSUPPORTED[key])
            elif key not in fields:
                close = difflib.get_close_matches(key, fields, n=1)
                hint = f"did you mean '{close[0]}'?" if close else "known fields: " + ", ".join(fields)
                self.error(prefix + key, f"unknown field; {hint}")
        return value

    def number(self, path, x, gt=None, ge=None, lt=None, le=None, integer=False, unit=""):
        kind = "an integer" if integer else "a number"
        if not _is_number(x) or (integer and not isinstance(x, numbers.Integral) and not float(x).is_integer()):
            self.error(path, f"expected {kind}, got {_show(x)}")
            return None
        if not math.isfinite(x):
            self.error(path, f"expected a finite number, got {x}")
            return None
        if integer and abs(x) > 2**31 - 1:
            self.error(path, f"expected an integer of at most {2**31 - 1}, got {x:g}")
            return None
        x = int(x) if integer else float(x)
        bounds = [(b, w, f) for b, w, f in ((gt, ">", operator.gt), (ge, ">=", operator.ge),
                                            (lt, "<", operator.lt), (le, "<=", operator.le)) if b is not None]
        if not all(f(x, b) for b, _, f in bounds):
            limits = " and ".join(f"{w} {b:g}" for b, w, _ in bounds) + (f" ({unit})" if unit else "")
            self.error(path, f"must be {limits}, got {x:g}")
            return None
        return x

    def device(self, path, x):
        # "gpu" (the thesis's example) is accepted: Simulation warns that the step runs on the CPU
        return self.choice(path, x, ("cpu", "auto", "gpu"))

    def number_or_auto(self, path, x, what="a number >= 0", unit=""):
        """A number >= 0 or the string "auto"; ``what`` names the number in the error."""
        if x == "auto":
            return x
        if isinstance(x, str):
            self.error(path, f'expected {what} or "auto", got {_show(x)}')
            return None
        return self.number(path, x, ge=0, unit=unit)

    def sound_speed(self, path, x):
        return self.number_or_auto(path, x, "a speed in m/s (>= 0, 0 for incompressible)",
                                   unit="m/s; 0 for incompressible, or \"auto\"")

    def optional_positive(self, path, x, unit=""):
        return None if x is None else self.number(path, x, gt=0, unit=unit)

    def choice(self, path, x, choices, aliases=None):
        if isinstance(x, str) and x in choices:
            return x
        if isinstance(x, str) and aliases and x in aliases:
            return aliases[x]
        close = difflib.get_close_matches(x, choices, n=1) if isinstance(x, str) else []
        hint = f"; did you mean '{close[0]}'?" if close else ""
        self.error(path, f"expected one of {', '.join(map(_show, choices))}, got {_show(x)}{hint}")
        return None

    def int_choice(self, path, x, meanings):
        x = self.number(path, x, integer=True)
        if x is not None and x not in meanings:
            self.error(path, "expected " + ", ".join(f"{k} ({m})" for k, m in meanings.items()) + f", got {x}")
            return None
        return x

    def boolean(self, path, x):
        if not isinstance(x, bool):
            self.error(path, f"expected true or false, got {_show(x)}")
            return None
        return x

    def string(self, path, x):
        if not isinstance(x, str):
            self.error(path, f"expected a string, got {_show(x)}")
            return None
        return x

    def vector(self, path, x):
        d = self.d
        if not isinstance(x, (list, tuple)):
            self.error(path, f"expected a list of {d} numbers, got {_show(x)}")
            return None
        if len(x) != d:
            self.error(path, f"expected {d} coordinates (dimensions = {self.d}), got {len(x)}")
            return None
        comps = [self.number(f"{path}[{i}]", c) for i, c in enumerate(x)]
        for i, c in enumerate(comps):
            if c is not None and abs(c) > VECTOR_LIMIT:
                self.error(f"{path}[{i}]", f"{c:g} is beyond {VECTOR_LIMIT:g} (SI units: m, m/s, m/s^2); check the value")
                comps[i] = None
        return None if None in comps else comps

    def points(self, path, x, at_least=0, exactly=None):
        if not isinstance(x, (list, tuple)) or (x and not isinstance(x[0], (list, tuple))):
            self.error(path, f"expected a list of points [[x, y{', z' if self.d == 3 else ''}], ...], got {_show(x)}")
            return None
        if exactly is not None and len(x) != exactly:
            self.error(path, f"expected exactly {exactly} points, got {len(x)}")
            return None
        if len(x) < at_least:
            self.error(path, f"expected at least {at_least} points, got {len(x)}")
            return None
        pts = [self.vector(f"{path}[{i}]", p) for i, p in enumerate(x)]
        return None if None in pts else pts

    def section(self, path, raw, checks, extra=(), unsupported=(), satisfied=(), defaults_key=None):
        """Checks the fields of one object: ``checks`` maps field -> function(path, value).

        ``extra`` fields are allowed but left to the caller, as are the required ``satisfied`` ones.
        Returns the checked fields with defaults filled in, and the raw object ({} if it is not one).
        """
        defaults = CASE_DEFAULTS[path if defaults_key is None else defaults_key]
        given = self.obj(path, raw, tuple(defaults) + tuple(extra), unsupported)
        out = {}
        for key, default in defaults.items():
            sub = f"{path}.{key}" if path else key
            if given is not None and key in given:
                out[key] = checks[key](sub, given[key])
            elif default is REQUIRED:
                if given is not None and key not in satisfied:
                    self.error(sub, "required field is missing")
                out[key] = None
            else:
                out[key] = self.default(default)
        return out, given if given is not None else {}

    def default(self, value):
        if value == "zeros":
            return [0.0] * self.d
        if value == "gravity":
            return [0.0] * (self.d - 1) + [-9.81]
        return list(value) if isinstance(value, list) else value

    # ---- the case -------------------------------------------------------------------------------
    def case(self, raw, default_name):
        if not isinstance(raw, dict):
            self.error("", f"expected a JSON object {{...}}, got {_show(raw)}")
            return {}
        if "dimensions" not in raw:
            self.error("dimensions", "required field is missing; set 2 or 3")
        else:
            self.d = self.int_choice("dimensions", raw["dimensions"], {2: "2D", 3: "3D"})
        if self.d is None:  # every vector's length depends on it: report unknown fields and stop
            self.obj("", raw, _TOP_FIELDS)
            return {}

        top, _ = self.section("", raw, {
            "name": self.name, "description": self.string, "dimensions": lambda p, x: self.d,
            "precision": lambda p, x: self.choice(p, x, ("single", "double")),
            "device": lambda p, x: self.device(p, x),
            "gravity": self.vector,
            "end_time": lambda p, x: self.optional_positive(p, x, "s"),
        }, extra=_TOP_FIELDS[len(CASE_DEFAULTS[""]):])
        case = {k: top[k] for k in CASE_DEFAULTS[""]}
        if "name" not in raw:
            case["name"] = default_name

        # domain first: flood points are checked against it
        case["domain"] = self.domain(raw.get("domain", {}))
        case["fluid"] = self.fluid(raw.get("fluid"), "fluid" in raw, case["domain"])
        case["pressure_solver"], _ = self.section("pressure_solver", raw.get("pressure_solver", {}), {
            "solver": lambda p, x: self.choice(p, x, SOLVERS, SOLVER_ALIASES),
            "max_iterations": lambda p, x: self.number(p, x, ge=1, le=1e6, integer=True),
            "max_error": lambda p, x: self.number(p, x, gt=0, lt=1),
            "preconditioner": lambda p, x: self.choice(p, x, ("auto", "jacobi", "amg", "none")),
            "positive_stencil": lambda p, x: self.choice(p, x, ("auto", "none", "all", "next_to_dirichlet")),
            "wall_neumann": lambda p, x: self.choice(p, x, ("taylor", "second_order")),
        })
        case["integration"] = self.integration(raw.get("integration", {}))
        case["resolution"], _ = self.section("resolution", raw.get("resolution", {}), {
            "spacing": lambda p, x: self.number(p, x, gt=0, unit="m"),
            "compact_radius": lambda p, x: self.number(p, x, gt=1.0, le=5.0, unit="units of spacing"),
        })
        case["reordering"], _ = self.section("reordering", raw.get("reordering", {}), {
            "iterations": lambda p, x: self.number(p, x, ge=0, le=1000, integer=True),
            "radius": lambda p, x: self.number(p, x, gt=1, unit="units of spacing"),
            "min_pair_distance": lambda p, x: self.number(p, x, ge=0, lt=1, unit="units of spacing"),
            "compression": lambda p, x: self.number(p, x, gt=0),
            "velocity": lambda p, x: self.choice(p, x, ("keep", "take_back", "projection")),
            "two_sided": lambda p, x: self.boolean(p, x),
            "density_correction": lambda p, x: x if x == "auto" else self.number(p, x, ge=0, le=1),
        }, unsupported=("take_back",))
        case["free_surface"], _ = self.section("free_surface", raw.get("free_surface", {}), {
            "detect": lambda p, x: self.boolean(p, x),
            "threshold": lambda p, x: self.number(p, x, gt=0, lt=1),
            "scan_radius": lambda p, x: self.number(p, x, gt=0, lt=1, unit="units of spacing"),
        })
        case["divergence_damping"], _ = self.section("divergence_damping", raw.get("divergence_damping", {}), {
            "lambda_c": lambda p, x: self.number(p, x, ge=0),
            "c_min": lambda p, x: self.number(p, x, ge=0, unit="m/s"),
            "lambda_b": lambda p, x: self.number(p, x, ge=0),
            "wall_layers": lambda p, x: self.number(p, x, ge=0, unit="units of spacing"),
            "density_source": lambda p, x: self.number_or_auto(p, x),
            "sound_speed": self.sound_speed,
        }, unsupported=("lambda_v",))
        case["output"], _ = self.section("output", raw.get("output", {}), {
            "directory": self.directory,
            "interval": lambda p, x: self.optional_positive(p, x, "s"),
            "probes_every_step": self.boolean,
            "checkpoint_interval": lambda p, x: self.optional_positive(p, x, "s"),
        })
        case["statistics"], _ = self.section("statistics", raw.get("statistics", {}), {
            "start": lambda p, x: self.number(p, x, ge=0, unit="s"),
            "event_threshold": lambda p, x: None if x is None else self.number(p, x, unit="Pa"),
        })
        case["patches"] = self.patches(raw.get("patches"), "patches" in raw)
        if "tank" in raw:
            self.open_tank(raw["tank"], case["patches"])

        case["bodies"] = self.bodies(case["patches"])

        probes = self.points("probes", raw.get("probes", [])) or []
        names = [f"p{i}" for i in range(len(probes))]
        owners = [None] * len(probes)
        for pname, patch in case["patches"].items():
            mine = [list(p) for p in patch.get("probes") or []]
            probes += mine
            names += [f"{pname}.p{i}" for i in range(len(mine))]
            owners += [pname] * len(mine)
        case["probes"] = probes
        case["probe_names"] = names
        case["probe_patches"] = owners  # the patch a probe is fixed to (it moves with its body), or None
        case["waves"] = self.waves(raw["waves"]) if "waves" in raw else None
        case["relaxation_zones"] = self.relaxation_zones(raw.get("relaxation_zones", {}), case["waves"],
                                                         case["patches"])
        case["momentum_sources"] = self.momentum_sources(raw.get("momentum_sources", {}), case["waves"])
        for pname, patch in case["patches"].items():
            if patch.get("type") == "inlet" and case["waves"] is None:
                self.error(f"patches.{pname}.type", "an inlet imposes the far field of the waves section; add one "
                                                    "(theory \"current\" for a steady inflow)")
        case["wave_probes"] = self.points("wave_probes", raw.get("wave_probes", [])) or []
        case["wave_probe_names"] = [f"w{i}" for i in range(len(case["wave_probes"]))]
        return case

    def waves(self, raw):
        out, given = self.section("waves", raw, {
            "theory": lambda p, x: self.choice(p, x, tuple(WAVE_THEORIES)),
            "still_water_level": lambda p, x: self.number(p, x, unit="m"),
            "origin": self.wave_origin,
            "height": lambda p, x: self.number(p, x, ge=0, unit="m"),
            "period": lambda p, x: self.number(p, x, gt=0, unit="s"),
            "depth": lambda p, x: self.number(p, x, gt=0, unit="m"),
            "direction": lambda p, x: self.number(p, x, unit="degrees"),
            "phase": lambda p, x: self.number(p, x, unit="degrees"),
            "stretching": lambda p, x: self.choice(p, x, ("wheeler", "none")),
            "hs": lambda p, x: self.number(p, x, ge=0, unit="m"),
            "tp": lambda p, x: self.number(p, x, gt=0, unit="s"),
            "spectrum": lambda p, x: self.choice(p, x, ("jonswap", "pierson_moskowitz")),
            "gamma": lambda p, x: self.number(p, x, ge=1, le=20),
            "components": lambda p, x: self.number(p, x, ge=1, le=100000, integer=True),
            "seed": lambda p, x: self.number(p, x, ge=0, integer=True),
            "velocity": self.vector,
            "order": lambda p, x: self.number(p, x, ge=2, le=50, integer=True),
            "return_current": self.boolean,
            "ramp": lambda p, x: self.number(p, x, ge=0, unit="s"),
        })
        theory = out.get("theory")
        if theory in WAVE_THEORIES:
            for key in WAVE_THEORIES[theory]:
                if key not in given:
                    self.error(f"waves.{key}", f"required for theory \"{theory}\"; add it")
        if theory == "fenton" and "stretching" in given:
            self.error("waves.stretching", "not used by theory \"fenton\" (its series holds up to the surface); remove it")
        if theory != "fenton" and "order" in given:
            self.error("waves.order", f"only used by theory \"fenton\" (the number of Fourier terms), not \"{theory}\"; "
                                      "remove it")
        if theory == "current" and out.get("return_current"):
            self.error("waves.return_current", "only for waves (a current has no mass transport to return); remove it")
        if out.get("origin") is None:
            out["origin"] = [0.0] * (self.d - 1)
        return out

    def wave_origin(self, path, x):
        v = [x] if self.d == 2 and isinstance(x, (int, float)) and not isinstance(x, bool) else x
        if not isinstance(v, list) or len(v) != self.d - 1 or not all(
                isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c) for c in v):
            self.error(path, f"expected the horizontal coordinates of the waves' origin ({self.d - 1} number"
                             f"{'s' if self.d > 2 else ''}), got {_show(x)}")
            return None
        return [float(c) for c in v]

    def relaxation_zones(self, raw, waves, patches):
        if not isinstance(raw, dict):
            self.error("relaxation_zones", f"expected an object {{\"name\": {{...}}, ...}}, got {_show(raw)}")
            return {}
        faces = tuple(f for f in OUTER_FACES if OUTER_FACES[f][0] < self.d)
        out = {}
        for name, z in raw.items():
            path = f"relaxation_zones.{name}"
            zone, given = self.section(path, z, {
                "min": self.vector, "max": self.vector,
                "outer": lambda p, x: self.choice(p, x, faces),
                "patch": self.string,
                "width": lambda p, x: self.number(p, x, gt=0, unit="m"),
                "target": lambda p, x: self.choice(p, x, ("waves", "still", "outgoing")),
                "weighting": lambda p, x: self.choice(p, x, ("exponential", "spiky", "bell")),
                "beta": lambda p, x: self.number(p, x, gt=0),
                "rate": lambda p, x: None if x is None else self.number(p, x, ge=0, unit="1/s"),
                "velocity": self.boolean, "source": self.boolean, "elevation": self.boolean,
                "still_water_level": self.number,
            }, defaults_key="relaxation_zone")
            if zone.get("elevation") and zone.get("target") == "outgoing":
                self.error(f"{path}.elevation", "an \"outgoing\" zone has no elevation to relax to; use target "
                                                "\"waves\" or \"still\", or remove elevation")
            if zone.get("elevation") and zone.get("target") == "still" and zone.get("still_water_level") is None \
                    and (waves or {}).get("still_water_level") is None:
                self.error(f"{path}.still_water_level", "elevation with target \"still\" needs the level to relax "
                                                        "to (the case's vertical coordinate of the still water)")
            if "still_water_level" in given and zone.get("target") != "still":
                self.error(f"{path}.still_water_level", "only a \"still\" target takes a level (a wave's is the "
                                                        "waves section's); remove it")
            if "patch" in given:  # a band along a patch; min and max optionally clip it
                if "outer" in given:
                    self.error(f"{path}.outer", "a zone along a patch has the patch as its outer face; remove outer")
                if "width" not in given:
                    self.error(f"{path}.width", "required with patch: the zone's extent from the patch, m")
                if ("min" in given) != ("max" in given):
                    self.error(f"{path}.{'max' if 'min' in given else 'min'}",
                               "a band's clip box needs both min and max")
                if zone.get("patch") is not None and zone["patch"] not in patches:
                    self.error(f"{path}.patch", f"no patch named {zone['patch']!r}")
                elif zone.get("patch") is not None and patches[zone["patch"]].get("type") == "free_surface":
                    self.error(f"{path}.patch", "a zone lies along a solid, open or inlet patch, not a free surface")
            else:
                for key in ("min", "max", "outer"):
                    if key not in given:
                        self.error(f"{path}.{key}", "required field is missing (or give patch and width: a zone "
                                                    "along a patch)")
                if "width" in given:
                    self.error(f"{path}.width", "only a zone along a patch has a width; add patch or remove width")
            if zone.get("min") is not None and zone.get("max") is not None and not all(
                    a < b for a, b in zip(zone["min"], zone["max"])):
                self.error(f"{path}.max", "must exceed min along every axis")
            if zone.get("target") == "waves" and waves is None:
                self.error(f"{path}.target", "\"waves\" needs a waves section (the far field); add one or use \"still\"")
            out[name] = zone
        return out

    def momentum_sources(self, raw, waves):
        if not isinstance(raw, dict):
            self.error("momentum_sources", f"expected an object {{\"name\": {{...}}, ...}}, got {_show(raw)}")
            return {}
        out = {}
        for name, z in raw.items():
            path = f"momentum_sources.{name}"
            src, _ = self.section(path, z, {
                "centre": self.vector,
                "width": lambda p, x: self.number(p, x, gt=0, unit="m"),
                "ramp": lambda p, x: None if x is None else self.number(p, x, ge=0, unit="s"),
            }, defaults_key="momentum_source")
            if waves is None:
                self.error(path, "a momentum source makes the waves of the waves section; add one")
            elif waves.get("theory") not in ("airy", "stokes2", "irregular"):
                self.error(path, f"a momentum source makes airy, stokes2 or irregular waves, not theory "
                                 f"\"{waves.get('theory')}\"")
            out[name] = src
        return out

    def name(self, path, x):
        x = self.string(path, x)
        if x is not None and (not x.strip() or x in (".", "..") or any(c in x for c in "/\\")):
            self.error(path, f"must be usable as a file name (no '/' or '\\', not empty), got {_show(x)}")
            return None
        return x

    def directory(self, path, x):
        if x is None:
            return None
        x = self.string(path, x)
        if x is not None and not x:
            self.error(path, "must not be empty; remove the field to let the command line choose")
            return None
        return None if x is None else os.path.normpath(os.path.join(self.base_dir, os.path.expanduser(x)))

    def domain(self, raw):
        out, _ = self.section("domain", raw, {
            "min": lambda p, x: None if x is None else self.vector(p, x),
            "max": lambda p, x: None if x is None else self.vector(p, x),
        })
        lo, hi = out["min"], out["max"]
        if (lo is None) != (hi is None) and self.d in (2, 3):  # one side given: unbounded on the other
            if lo is None and "min" not in (raw or {}):
                out["min"] = lo = [-math.inf] * self.d
            elif hi is None and "max" not in (raw or {}):
                out["max"] = hi = [math.inf] * self.d
        if lo and hi and not all(a < b for a, b in zip(lo, hi)):
            self.error("domain.max", f"must be greater than domain.min in every coordinate (min = {lo}, max = {hi})")
            out["min"] = out["max"] = None  # so that nothing else is checked against it
        return out

    def fluid(self, raw, present, domain):
        if not present:
            self.error("fluid", "required section is missing; add \"fluid\": {\"density\": ..., \"viscosity\": ..., "
                                "\"flood_points\": [[...]]}")
            return {}
        single = isinstance(raw, dict) and "flood_point" in raw  # the thesis example's spelling
        out, given = self.section("fluid", raw, {
            "density": lambda p, x: self.number(p, x, gt=0, unit="kg/m^3"),
            "viscosity": lambda p, x: self.number(p, x, ge=0, unit="kinematic, m^2/s"),
            "flood_points": lambda p, x: self.points(p, x, at_least=1),
            "initial_velocity": self.vector,
            "initial_disorder": lambda p, x: self.number(p, x, ge=0, le=0.3, unit="spacings"),
            "disorder_seed": lambda p, x: self.number(p, x, ge=0, integer=True),
            "settle": lambda p, x: self.number(p, x, ge=0, le=10000, integer=True),
        }, extra=("flood_point",), satisfied=("flood_points",) if single else ())
        if single and "flood_points" in given:
            self.error("fluid.flood_point", "give either flood_point (one point) or flood_points (a list of points), "
                                            "not both")
        elif single:
            point = self.vector("fluid.flood_point", given["flood_point"])
            out["flood_points"] = [point] if point else None
        lo, hi = domain["min"], domain["max"]
        for i, p in enumerate(out["flood_points"] or []):
            if (lo and any(a < b for a, b in zip(p, lo))) or (hi and any(a > b for a, b in zip(p, hi))):
                self.error(f"fluid.flood_points[{i}]", f"{p} lies outside the domain box; move it inside")
        return out

    def integration(self, raw):
        out, given = self.section("integration", raw, {
            "velocity": lambda p, x: self.int_choice(p, x, {1: "BDF1", 2: "BDF2", 3: "BDFA"}),
            "position": lambda p, x: self.int_choice(p, x, {1: "first order", 2: "second order",
                                                           3: "jerk-corrected (3.89)"}),
        }, extra=("time_step",))
        ts, ts_given = self.section("integration.time_step", given.get("time_step", {}), {
            "mode": lambda p, x: self.choice(p, x, ("adaptive", "fixed")),
            "fixed": lambda p, x: self.number(p, x, gt=0, unit="s"),
            "cfl": lambda p, x: self.number(p, x, gt=0),
            "min_distance": lambda p, x: self.number(p, x, ge=0, lt=1, unit="units of spacing"),
            "wall_pairs": lambda p, x: self.boolean(p, x),
            "viscous": lambda p, x: self.number(p, x, gt=0, le=1),
            "max": lambda p, x: self.optional_positive(p, x, "s"),
            "initial": lambda p, x: self.optional_positive(p, x, "s"),
        })
        if ts["mode"] == "fixed" and "fixed" not in ts_given:
            self.error("integration.time_step.fixed", "required when mode is \"fixed\"; give the time step in s")
        if ts["mode"] == "adaptive" and "fixed" in ts_given:
            self.error("integration.time_step.fixed", "only used when mode is \"fixed\"; set \"mode\": \"fixed\" "
                                                      "or remove it")
            ts["fixed"] = None
        if ts["initial"] and ts["max"] and ts["initial"] > ts["max"]:
            self.error("integration.time_step.initial", f"must not exceed max ({ts['max']:g} s), got {ts['initial']:g}")
        out["time_step"] = ts
        return out

    # ---- patches --------------------------------------------------------------------------------
    def patches(self, raw, present):
        if not present:
            self.error("patches", "required section is missing; add at least one patch of type \"solid\"")
            return {}
        if not isinstance(raw, dict):
            self.error("patches", f"expected an object {{\"name\": {{...}}, ...}}, got {_show(raw)}")
            return {}
        for key in getattr(raw, "duplicates", ()):
            self.error(f"patches.{key}", "given more than once; rename one")
        out = {name: self.patch(f"patches.{name}", p) for name, p in raw.items()}
        if not any(p.get("type") == "solid" for p in out.values()):
            self.error("patches", "at least one patch of type \"solid\" is required (the walls that hold the fluid)")
        return out

    def open_tank(self, raw, patches):
        """Appendix J's ``tank``: the box of the external open boundaries, added to ``patches`` as an
        open box patch named ``tank`` (``open_tank`` where a patch has that name)."""
        tank, given = self.section("tank", raw, {"min": self.vector, "max": self.vector})
        if not given or tank["min"] is None or tank["max"] is None:
            return
        name = next((n for n in ("tank", "open_tank") if n not in patches), None)
        if name is None:
            self.error("tank", "patches named 'tank' and 'open_tank' exist; rename one (the tank's open box "
                               "joins the patches under the first of these names that is free)")
            return
        patches[name] = self.patch("tank", {"type": "open", "geometry": "box", "min": given["min"],
                                            "max": given["max"]})

    def patch(self, path, raw):
        every = tuple(CASE_DEFAULTS["patch"]) + tuple(f for fs in _GEOMETRY_FIELDS.values() for f in fs)
        raw = self.obj(path, raw, tuple(dict.fromkeys(every))) or {}
        kind = self.choice(f"{path}.type", raw["type"], ("solid", "free_surface", "open", "inlet")) if "type" in raw else None
        geometry = self.choice(f"{path}.geometry", raw["geometry"], tuple(GEOMETRIES)) if "geometry" in raw else None
        for key in ("type", "geometry"):
            if key not in raw:
                self.error(f"{path}.{key}", "required field is missing")
        if geometry and self.d not in GEOMETRIES[geometry]:
            names = [f"{g!r}" for g, ds in GEOMETRIES.items() if self.d in ds]
            dims = ", ".join(names[:-1]) + " or " + names[-1]
            self.error(f"{path}.geometry", f"{geometry!r} is not available in {self.d}D; use {dims}")
            geometry = None
        own = _GEOMETRY_FIELDS.get(geometry, ())
        for key in raw:
            if geometry and key in every and key not in CASE_DEFAULTS["patch"] and key not in own:
                self.error(f"{path}.{key}", f"not used by geometry {geometry!r}; remove it")
        if kind in ("free_surface", "open", "inlet"):
            for key in ("wall", "wall_velocity", *MOTION_FIELDS, *FREE_FIELDS, "body", "centre_of_gravity", "frame"):
                if key in raw:
                    what = "walls" if key.startswith("wall") else "motion"
                    self.error(f"{path}.{key}", f"only solid patches have {what}; remove it")

        out = {"type": kind, "geometry": geometry}
        if geometry in ("polyline", "triangle", "quad"):
            out["points"] = self.patch_points(f"{path}.points", raw, geometry)
            if geometry == "polyline":
                pts = out["points"]
                out["closed"] = (self.boolean(f"{path}.closed", raw["closed"]) if "closed" in raw
                                 else bool(pts) and pts[0] == pts[-1])
        elif geometry == "box":
            for key in ("min", "max"):
                out[key] = self.vector(f"{path}.{key}", raw[key]) if key in raw else None
                if key not in raw:
                    self.error(f"{path}.{key}", "required for geometry 'box'")
            if out["min"] and out["max"] and not all(a < b for a, b in zip(out["min"], out["max"])):
                self.error(f"{path}.max", f"must be greater than min in every coordinate "
                                          f"(min = {out['min']}, max = {out['max']})")
        elif geometry == "mesh":
            out["file"] = self.mesh_file(f"{path}.file", raw)
            out["scale"] = self.number(f"{path}.scale", raw["scale"], gt=0) if "scale" in raw else 1.0
        checks = {
            "translate": self.vector,
            "rotate": lambda p, x: None if x is None else self.rotation(p, x),
            "wall": lambda p, x: self.choice(p, x, ("no_slip", "free_slip")),
            "wall_velocity": self.vector,
            "probes": self.points,
            "body": self.name,
            "centre_of_gravity": lambda p, x: None if x is None else self.vector(p, x),
            "velocity": lambda p, x: None if x is None else self.rate_table(p, x, angular=False),
            "angular_velocity": lambda p, x: None if x is None else self.rate_table(p, x, angular=True),
            "oscillation": lambda p, x: None if x is None else self.oscillation(p, x),
            "motion": lambda p, x: None if x is None else self.motion_table(p, x),
            "wavemaker": lambda p, x: None if x is None else self.wavemaker(p, x),
            "frame": lambda p, x: self.choice(p, x, ("inertial", "body")),
            "mass": lambda p, x: None if x is None else self.number(p, x, gt=0, unit="kg" + ("/m" if self.d == 2 else "")),
            "density": lambda p, x: None if x is None else self.number(p, x, gt=0, unit="kg/m^3"),
            "inertia": lambda p, x: None if x is None else self.inertia(p, x),
            "initial_velocity": lambda p, x: None if x is None else self.vector(p, x),
            "initial_angular_velocity": lambda p, x: None if x is None else self.angular(p, x),
            "degrees_of_freedom": lambda p, x: None if x is None else self.degrees_of_freedom(p, x),
            "added_mass": lambda p, x: self.number_or_auto(p, x, "a mass >= 0", "kg"),
            "loads": lambda p, x: self.choice(p, x, ("surface", "points")),
        }
        for key, check in checks.items():
            sub = f"{path}.{key}"
            out[key] = check(sub, raw[key]) if key in raw else self.default(CASE_DEFAULTS["patch"][key])
        if kind != "solid":
            out["wall"] = out["wall_velocity"] = None
        return out

    # ---- moving bodies ---------------------------------------------------------------------------
    def angular(self, path, x):
        """An angular quantity: a number in 2D (about z), a 3-vector in 3D."""
        if self.d == 2:
            return self.number(path, x)
        return self.vector(path, x) if self.d == 3 else None

    def inertia(self, path, x):
        """2D: I_zz (kg m^2/m); 3D: [Ixx, Iyy, Izz] or a symmetric 3 x 3 matrix (kg m^2)."""
        if self.d == 2:
            return self.number(path, x, gt=0, unit="kg m^2/m")
        if isinstance(x, list) and len(x) == 3 and all(_is_number(v) for v in x):
            x = [[x[0], 0, 0], [0, x[1], 0], [0, 0, x[2]]]
        ok = (isinstance(x, list) and len(x) == 3 and all(isinstance(r, list) and len(r) == 3 and
                                                          all(_is_number(v) for v in r) for r in x))
        if not ok:
            self.error(path, f"expected [Ixx, Iyy, Izz] or a 3 x 3 matrix about the centre of gravity, got {_show(x)}")
            return None
        m = [[float(v) for v in r] for r in x]
        if any(abs(m[i][j] - m[j][i]) > 1e-9 * (abs(m[i][j]) + abs(m[j][i]) + 1e-300) for i in range(3) for j in range(3)):
            self.error(path, "must be symmetric")
            return None
        import numpy as np
        if np.linalg.eigvalsh(np.asarray(m)).min() <= 0:
            self.error(path, "must be positive definite (every principal moment > 0)")
            return None
        return m

    def degrees_of_freedom(self, path, x):
        names = DEGREES_OF_FREEDOM[self.d]
        if not isinstance(x, list) or not all(isinstance(v, str) for v in x):
            self.error(path, f"expected a list of the free degrees of freedom among {list(names)}, got {_show(x)}")
            return None
        bad = [v for v in x if v not in names]
        if bad:
            self.error(path, f"unknown degree(s) of freedom {bad}; choose among {list(names)} "
                             f"(translations along x, y{', z' if self.d == 3 else ''}, rotations r*)")
            return None
        return [v for v in names if v in x]

    def rate_table(self, path, x, angular):
        """[[t, value], ...] with increasing times."""
        what = "[[t, omega], ...]" if angular else "[[t, [u, v" + (", w" if self.d == 3 else "") + "]], ...]"
        if not isinstance(x, list) or not x:
            self.error(path, f"expected a table {what} with at least one row, got {_show(x)}")
            return None
        rows, last = [], -math.inf
        for i, row in enumerate(x):
            if not isinstance(row, list) or len(row) != 2:
                self.error(f"{path}[{i}]", f"expected a row [t, value] as in {what}, got {_show(row)}")
                return None
            t = self.number(f"{path}[{i}][0]", row[0], unit="s")
            v = self.angular(f"{path}[{i}][1]", row[1]) if angular else self.vector(f"{path}[{i}][1]", row[1])
            if t is None or v is None:
                return None
            if not t > last:
                self.error(f"{path}[{i}][0]", f"times must increase from row to row ({t:g} after {last:g})")
                return None
            last = t
            rows.append([t, v])
        return rows

    def oscillation(self, path, x):
        x = self.obj(path, x, ("period", "direction", "axis", "damping"))
        if x is None:
            return None
        out = {"period": self.number(f"{path}.period", x["period"], gt=0, unit="s") if "period" in x else None,
               "direction": self.vector(f"{path}.direction", x["direction"]) if "direction" in x else [0.0] * self.d,
               "axis": (self.angular(f"{path}.axis", x["axis"]) if "axis" in x
                        else (0.0 if self.d == 2 else [0.0, 0.0, 0.0])),
               "damping": self.number(f"{path}.damping", x["damping"], ge=0, unit="1/s") if "damping" in x else 0.0}
        if "period" not in x:
            self.error(f"{path}.period", "required field is missing (the oscillation's period, s)")
        return out

    def wavemaker(self, path, x):
        x = self.obj(path, x, ("type", "height", "period", "depth", "ramp", "direction", "hinge"))
        if x is None:
            return None
        out = {"type": None, "height": None, "period": None, "depth": None, "ramp": 2.0, "direction": 0.0, "hinge": None}
        for key in ("type", "height", "period", "depth"):
            if key not in x:
                self.error(f"{path}.{key}", "required field is missing")
        if "type" in x:
            out["type"] = self.choice(f"{path}.type", x["type"], ("piston", "flap"))
        if "height" in x:
            out["height"] = self.number(f"{path}.height", x["height"], ge=0, unit="m")
        for key, unit in (("period", "s"), ("depth", "m")):
            if key in x:
                out[key] = self.number(f"{path}.{key}", x[key], gt=0, unit=unit)
        if "ramp" in x:
            out["ramp"] = self.number(f"{path}.ramp", x["ramp"], ge=0, unit="periods")
        if "direction" in x:
            out["direction"] = self.number(f"{path}.direction", x["direction"], unit="degrees")
        if "hinge" in x:
            out["hinge"] = self.vector(f"{path}.hinge", x["hinge"])
        elif out["type"] == "flap":
            self.error(f"{path}.hinge", "required for a flap: the point on the floor it turns about")
        return out

    def motion_table(self, path, x):
        """{"file": CSV, "angles": "degrees" | "radians"} (or the file name alone), read here."""
        if isinstance(x, str):
            x = {"file": x}
        x = self.obj(path, x, ("file", "angles"))
        if x is None:
            return None
        unit = self.choice(f"{path}.angles", x["angles"], ("degrees", "radians")) if "angles" in x else "degrees"
        if "file" not in x:
            self.error(f"{path}.file", "required field is missing (a CSV of time, displacement and angles)")
            return None
        name = self.string(f"{path}.file", x["file"])
        if name is None:
            return None
        full = os.path.normpath(os.path.join(self.base_dir, os.path.expanduser(name)))
        try:
            with open(full, encoding="utf-8") as f:
                lines = [ln.strip() for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
        except OSError as e:
            self.error(f"{path}.file", f"cannot read {full}: {e.strerror or e} (relative paths start at the case "
                                       "file's folder)")
            return None
        rows = []
        for k, line in enumerate(lines):
            cells = [c.strip() for c in line.replace(";", ",").split(",")]
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                if k == 0:
                    continue  # a header line
                self.error(f"{path}.file", f"{full}, line {k + 1}: not numbers: {line[:60]!r}")
                return None
        turn = 1 if self.d == 2 else 3
        widths = {1 + self.d, 1 + self.d + turn}
        if len(rows) < 2 or any(len(r) not in widths for r in rows) or len({len(r) for r in rows}) != 1:
            self.error(f"{path}.file", f"{full}: expected at least two rows of {1 + self.d} columns (time, "
                                       f"displacement) or {1 + self.d + turn} (and the angle{'s' if turn > 1 else ''})")
            return None
        t = [r[0] for r in rows]
        if not all(math.isfinite(v) for r in rows for v in r) or any(b <= a for a, b in zip(t, t[1:])):
            self.error(f"{path}.file", f"{full}: times must increase from row to row and every value must be finite")
            return None
        scale = math.pi / 180 if unit == "degrees" else 1.0
        return {"file": full, "angles": unit, "time": t, "displacement": [r[1:1 + self.d] for r in rows],
                "angle": [([v * scale for v in r[1 + self.d:]] or [0.0] * turn) for r in rows]}

    def bodies(self, patches):
        """{body: {"patches": [...], "centre_of_gravity", and the motion fields}} from the patches."""
        bodies = {}
        for name, p in patches.items():
            if p.get("type") != "solid":
                continue
            moving = [k for k in MOTION_FIELDS if p.get(k) is not None]
            free = [k for k in FREE_FIELDS if p.get(k) is not None and p.get(k) != CASE_DEFAULTS["patch"][k]]
            body = p.get("body") or (name if moving or free else None)
            if body is None:
                continue
            b = bodies.setdefault(body, {"patches": [], "centre_of_gravity": None, "source": None, "frame": "inertial",
                                         "free": None, **{k: None for k in MOTION_FIELDS},
                                         **{k: None for k in FREE_FIELDS}})
            for k in ("added_mass", "loads"):
                b[k] = b[k] if b[k] is not None else CASE_DEFAULTS["patch"][k]
            b["patches"].append(name)
            if free:
                if moving:
                    self.error(f"patches.{name}.{free[0]}", f"a body moves either by a prescribed motion "
                                                            f"({moving[0]!r}) or freely (mass or density); remove one")
                    continue
                if b["free"] is not None and b["free"] != name:
                    self.error(f"patches.{name}.{free[0]}", f"body {body!r} already has its free-body fields on patch "
                                                            f"{b['free']!r}; give them on one patch of a body")
                    continue
                b["free"] = name
                for k in FREE_FIELDS:
                    b[k] = p.get(k) if p.get(k) is not None else b[k]
                if p.get("frame") == "body":
                    self.error(f"patches.{name}.frame", '"body" takes a body with a prescribed motion; a free body '
                                                        'moves in the inertial frame')
            if p.get("frame") == "body":
                b["frame"] = "body"
            if p.get("centre_of_gravity") is not None:
                if b["centre_of_gravity"] is not None and b["centre_of_gravity"] != p["centre_of_gravity"]:
                    self.error(f"patches.{name}.centre_of_gravity", f"body {body!r} has another centre_of_gravity on "
                                                                   "another of its patches; give it once")
                b["centre_of_gravity"] = p["centre_of_gravity"]
            wm = p.get("wavemaker")
            if wm and wm.get("type") == "flap" and wm.get("hinge") is not None:
                if p.get("centre_of_gravity") is not None and p["centre_of_gravity"] != wm["hinge"]:
                    self.error(f"patches.{name}.centre_of_gravity", "a flap turns about its hinge; remove the field")
                b["centre_of_gravity"] = wm["hinge"]
            if moving:
                if b["source"] is not None:
                    self.error(f"patches.{name}.{moving[0]}", f"body {body!r} already has its motion from patch "
                                                             f"{b['source']!r}; give the motion on one patch of a body")
                    continue
                b["source"] = name
                for k in MOTION_FIELDS:
                    b[k] = p.get(k)
        framed = [n for n, b in bodies.items() if b["frame"] == "body"]
        if len(framed) > 1:
            self.error(f"patches.{bodies[framed[1]]['patches'][0]}.frame", f"only one body can be the frame the case is "
                                                                          f"solved in; {framed[0]!r} already is")
        for name in framed[:1]:
            b = bodies[name]
            osc = b.get("oscillation") or {}
            axis = osc.get("axis") if osc else 0.0
            turns = (b.get("angular_velocity") or any(v != 0 for v in (axis if isinstance(axis, list) else [axis or 0.0]))
                     or (b.get("motion") and any(v for row in b["motion"]["angle"] for v in row)))
            if turns:
                self.error(f"patches.{b['source'] or b['patches'][0]}.frame",
                           '"body" takes a body that only translates (a turning frame adds centrifugal, Euler and '
                           'Coriolis forces); remove its rotation or use "inertial"')
        for body, b in bodies.items():
            if b["free"] is not None:
                if b["source"] is not None:
                    self.error(f"patches.{b['free']}.mass", f"body {body!r} has a prescribed motion on patch "
                                                            f"{b['source']!r}; a body is either prescribed or free")
                elif b["mass"] is None and b["density"] is None:
                    self.error(f"patches.{b['free']}.mass", f"free body {body!r} needs its mass (kg"
                                                            f"{'/m' if self.d == 2 else ''}) or its density (kg/m^3)")
                elif b["mass"] is not None and b["density"] is not None:
                    self.error(f"patches.{b['free']}.density", "give mass or density, not both")
                continue
            if b["source"] is None:
                self.error(f"patches.{b['patches'][0]}.body", f"body {body!r} has no motion: give velocity, "
                                                              "angular_velocity, oscillation or motion on one of its "
                                                              "patches, or mass or density for a free body")
        return bodies

    def patch_points(self, path, raw, geometry):
        if "points" not in raw:
            self.error(path, f"required for geometry {geometry!r}")
            return None
        pts = self.points(path, raw["points"], at_least=2, exactly=_POINT_COUNTS.get(geometry))
        for i in range(1, len(pts or ())):
            if pts[i] == pts[i - 1]:
                self.error(f"{path}[{i}]", f"repeats the previous point {pts[i]}; remove it")
        return pts

    def mesh_file(self, path, raw):
        if "file" not in raw:
            self.error(path, "required for geometry 'mesh' (an STL or OBJ file)")
            return None
        name = self.string(path, raw["file"])
        if name is None:
            return None
        full = os.path.normpath(os.path.join(self.base_dir, os.path.expanduser(name)))
        if not os.path.isfile(full):
            self.error(path, f"file not found: {full} (relative paths start at the case file's folder)")
            return None
        return full

    def rotation(self, path, x):
        if self.d == 2:
            if not _is_number(x):
                self.error(path, f"expected an angle in degrees (2D), got {_show(x)}")
                return None
            return self.number(path, x)
        if not isinstance(x, dict):
            self.error(path, f"expected {{\"axis\": [x, y, z], \"angle\": degrees}} (3D), got {_show(x)}")
            return None
        x = self.obj(path, x, ("axis", "angle")) or {}
        for key in ("axis", "angle"):
            if key not in x:
                self.error(f"{path}.{key}", "required field is missing")
        axis = self.vector(f"{path}.axis", x["axis"]) if "axis" in x else None
        if axis is not None and not any(axis):
            self.error(f"{path}.axis", "must be non-zero")
            axis = None
        angle = self.number(f"{path}.angle", x["angle"]) if "angle" in x else None
        return None if axis is None or angle is None else {"axis": axis, "angle": angle}

