"""Moving bodies (thesis §2.8): the laws a case gives them, and ``Simulation.bodies[NAME]``.

A body is one or more solid patches that move together (the case's ``body`` field; a patch with a
motion and no ``body`` is a body of its own name). Its motion comes from the case (appendix J
``velocity`` and ``oscillation``, an ``angular_velocity`` table, a ``motion`` table from a CSV
file; greenwater/solver/prescribed_motion.hpp evaluates them in C++) or from Python::

    sim = gw.Simulation.from_file("cases/sloshing_kishiev_2d/case.json")
    tank = sim.bodies["tank"]
    tank.position, tank.angle, tank.velocity, tank.force, tank.moment   # now / the last step's load
    tank.set_motion(lambda t: {"centre": [0.3 + 0.05 * math.sin(t), 0.15],
                               "velocity": [0.05 * math.cos(t), 0.0],
                               "acceleration": [-0.05 * math.sin(t), 0.0]})

A Python law is called once per step with the time the step ends at and returns a dict: "centre"
(the reference point in the world), "rotation" (2D: angle in radians; 3D: a 3 x 3 matrix),
"velocity", "acceleration", "angular_velocity", "angular_acceleration" (missing ones: zero, the
centre its t = 0 place). ``acceleration_law(a, ...)`` makes one from an acceleration alone.

Loads: the fluid's force on the body and its moment about the centre of gravity, summed over the
body's boundary points, each standing for spacing^(d-1) of wall: pressure p n plus the viscous
shear of the no-slip wall (bodies.cpp). ``body_NAME.csv`` holds them per step (``BODY_COLUMNS``).
"""

from __future__ import annotations

import numpy as np

from greenwater import _core

__all__ = ["Body", "BODY_COLUMNS", "prescribed_motion", "acceleration_law", "fastest_wall_speed", "mass_properties",
           "free_body_properties"]

#: Columns of body_NAME.csv: centre of gravity, orientation, velocities, the fluid's force on the
#: body and its moment about the centre of gravity (SI units, angles in radians).
BODY_COLUMNS = {
    2: ["time", "x", "y", "angle", "u", "v", "omega", "Fx", "Fy", "Mz"],
    3: ["time", "x", "y", "z", "qw", "qx", "qy", "qz", "u", "v", "w", "ox", "oy", "oz", "Fx", "Fy", "Fz", "Mx", "My",
        "Mz"],
}


def world_vertices(patches) -> np.ndarray:
    """The vertices of the body's patches ((spec, d) pairs) in world coordinates at t = 0."""
    from greenwater.geometry import patch_arrays, rotation_matrix

    out = []
    for spec, d in patches:
        v, _ = patch_arrays(spec, d)
        out.append(v @ rotation_matrix(d, spec.get("rotate")).T + np.asarray(spec.get("translate") or np.zeros(d), float))
    return np.concatenate(out)


def _world_geometry(patches):
    """[(vertices in the world at t = 0, primitives, closed)] of (spec, d) pairs."""
    from greenwater.geometry import patch_arrays, rotation_matrix

    out = []
    for spec, d in patches:
        v, prims = patch_arrays(spec, d)
        v = v @ rotation_matrix(d, spec.get("rotate")).T + np.asarray(spec.get("translate") or np.zeros(d), float)
        prims = np.asarray(prims)
        if prims.shape[1] == 2:  # segments: every vertex ends exactly two
            _, counts = np.unique(prims.ravel(), return_counts=True)
            closed = bool(len(counts)) and bool(np.all(counts == 2))
        else:  # every edge shared by exactly two triangles
            edges = np.sort(np.concatenate([prims[:, [0, 1]], prims[:, [1, 2]], prims[:, [2, 0]]]), axis=1)
            _, counts = np.unique(edges, axis=0, return_counts=True)
            closed = bool(len(counts)) and bool(np.all(counts == 2))
        out.append((v, np.asarray(prims), closed))
    return out


def mass_properties(patches, d: int) -> dict:
    """The region the closed patches ((spec, d) pairs) enclose, at unit density: "volume" (m^2 in
    2D), "centroid" (world, t = 0) and "inertia" about the centroid (2D: the polar moment J_zz; 3D:
    the 3 x 3 tensor). Sums over the segments (triangles) of signed triangles (tetrahedra) from
    the origin, whichever way the patches are oriented. ValueError for an open patch."""
    vol, first = 0.0, np.zeros(d)
    second = 0.0 if d == 2 else np.zeros((3, 3))
    for v, prims, closed in _world_geometry(patches):
        if not closed:
            raise ValueError("the body's patches must be closed to give its volume; close them or give mass, "
                             "centre_of_gravity and inertia")
        pv, sv, sm = 0.0, np.zeros(d), (0.0 if d == 2 else np.zeros((3, 3)))
        if d == 2:
            a, b = v[prims[:, 0]], v[prims[:, 1]]
            cross = a[:, 0] * b[:, 1] - b[:, 0] * a[:, 1]
            pv = cross.sum() / 2
            sv = ((a + b) * cross[:, None]).sum(axis=0) / 6
            sm = (cross * (a[:, 0] ** 2 + a[:, 0] * b[:, 0] + b[:, 0] ** 2 +
                           a[:, 1] ** 2 + a[:, 1] * b[:, 1] + b[:, 1] ** 2)).sum() / 12
        else:
            a, b, c = v[prims[:, 0]], v[prims[:, 1]], v[prims[:, 2]]
            det = np.einsum("ij,ij->i", a, np.cross(b, c))
            pv = det.sum() / 6
            sv = ((a + b + c) * det[:, None]).sum(axis=0) / 24
            s_all = a + b + c
            # the integral of x x^T over each tetrahedron (0, a, b, c): det/120 (a a^T + b b^T + c c^T + s s^T)
            sm = sum(np.einsum("i,ij,ik->jk", det, w, w) for w in (a, b, c, s_all)) / 120
        sign = 1.0 if pv >= 0 else -1.0  # a patch listed clockwise gives the negative of everything
        vol += sign * pv
        first += sign * sv
        second = second + sign * sm
    if not vol > 0:
        raise ValueError("the body's patches enclose no volume")
    centroid = first / vol
    if d == 2:
        inertia = float(second - vol * centroid @ centroid)
    else:
        cov = second - vol * np.outer(centroid, centroid)
        inertia = np.trace(cov) * np.eye(3) - cov
    return {"volume": float(vol), "centroid": centroid, "inertia": inertia}


def free_body_properties(d: int, body: dict, patches) -> dict:
    """mass, inertia, centre (of gravity, world at t = 0), free (d translations then the rotations),
    velocity, angular_velocity and added_mass (< 0: automatic) of a validated free body
    (case["bodies"][NAME] with "free" set): the fields given, the rest from the enclosed region at
    uniform density (mass_properties). ValueError when the geometry cannot give what is missing."""
    from greenwater.case import DEGREES_OF_FREEDOM

    need_geometry = body["mass"] is None or body["inertia"] is None or body["centre_of_gravity"] is None
    g = mass_properties(patches, d) if need_geometry else None
    mass = body["mass"] if body["mass"] is not None else body["density"] * g["volume"]
    centre = np.asarray(body["centre_of_gravity"] if body["centre_of_gravity"] is not None else g["centroid"], float)
    if body["inertia"] is not None:
        inertia = body["inertia"]
    else:
        inertia = g["inertia"] * (mass / g["volume"])  # uniform density about the centroid
        if body["centre_of_gravity"] is not None:  # parallel axis to the given centre
            r = centre - g["centroid"]
            inertia = inertia + mass * (r @ r if d == 2 else (r @ r) * np.eye(3) - np.outer(r, r))
    names = DEGREES_OF_FREEDOM[d]
    dofs = body["degrees_of_freedom"] if body["degrees_of_freedom"] is not None else list(names)
    rotations = 1 if d == 2 else 3
    return {"mass": float(mass), "inertia": float(inertia) if d == 2 else np.asarray(inertia, float).tolist(),
            "centre": centre.tolist(), "free": [n in dofs for n in names],
            "velocity": list(body["initial_velocity"] or [0.0] * d),
            "angular_velocity": (body["initial_angular_velocity"] if body["initial_angular_velocity"] is not None
                                 else (0.0 if rotations == 1 else [0.0, 0.0, 0.0])),
            "added_mass": -1.0 if body["added_mass"] in (None, "auto") else float(body["added_mass"]),
            "surface_loads": body.get("loads", "surface") == "surface"}


def default_centre(patches) -> np.ndarray:
    """The centre of the bounding box of the body's patches' vertices (world, t = 0)."""
    v = world_vertices(patches)
    return 0.5 * (v.min(axis=0) + v.max(axis=0))


def prescribed_motion(d: int, body: dict, centre, end: float = 600.0):
    """The core law (_core.PrescribedMotion{d}) of a validated case body (case["bodies"][NAME]);
    ``end``: how far a wavemaker's motion table reaches (s)."""
    law = getattr(_core, f"PrescribedMotion{d}")(np.asarray(centre, float).tolist())
    if body.get("velocity"):
        t = [r[0] for r in body["velocity"]]
        law.set_velocity_table(t, np.asarray([r[1] for r in body["velocity"]], float).reshape(-1, d))
    if body.get("angular_velocity"):
        t = [r[0] for r in body["angular_velocity"]]
        w = np.asarray([r[1] for r in body["angular_velocity"]], float)
        law.set_angular_velocity_table(t, w if d == 2 else w.reshape(-1, 3))
    osc = body.get("oscillation")
    if osc:
        axis = np.radians(np.asarray(osc["axis"], float))  # appendix J: the axis's magnitude in degrees
        law.set_oscillation(list(map(float, osc["direction"])), float(axis) if d == 2 else axis.tolist(),
                            float(osc["period"]), float(osc["damping"]))
    wm = body.get("wavemaker")
    if wm:  # a piston or flap: its Biesel stroke as a motion table (greenwater.waves)
        from greenwater import waves
        table = waves.wavemaker_motion(wm["type"], wm["height"], wm["period"], wm["depth"], end,
                                       ramp_periods=wm["ramp"], dimensions=d, direction=np.radians(wm["direction"]))
        law.set_motion_table(table["time"].tolist(), table["displacement"],
                             table["angle"] if d == 2 else table["angle"])
    table = body.get("motion")
    if table:
        t = np.asarray(table["time"], float)
        disp = np.asarray(table["displacement"], float).reshape(-1, d)
        ang = np.asarray(table["angle"], float).reshape(len(t), -1)
        # relative to the table's values at t = 0: the patches' coordinates are the body at t = 0
        disp = disp - np.array([np.interp(0.0, t, disp[:, k]) for k in range(d)])
        ang = ang - np.array([np.interp(0.0, t, ang[:, k]) for k in range(ang.shape[1])])
        law.set_motion_table(t.tolist(), disp, ang[:, 0] if d == 2 else ang)
    return law


def fastest_wall_speed(law, d: int, vertices, centre, end: float, samples: int = 2000) -> float:
    """The largest speed of the body's vertices (t = 0 world coordinates) over [0, end], sampled:
    |g_COG + omega x r| at the law's motion."""
    c0 = np.asarray(centre, float)
    r0 = np.asarray(vertices, float).reshape(-1, d) - c0
    best = 0.0
    for t in np.linspace(0.0, end, samples):
        m = law(float(t))
        R = np.asarray(m["rotation"])
        r = r0 @ R.T
        w = np.asarray(m["angular_velocity"], float)
        if d == 2:
            rot = float(w) * np.c_[-r[:, 1], r[:, 0]]
        else:
            rot = np.cross(w, r)
        best = max(best, float(np.max(np.linalg.norm(np.asarray(m["velocity"]) + rot, axis=1))))
    return best


def acceleration_law(acceleration, centre, velocity0=None, dt: float = 1e-4):
    """A Python law from a translational acceleration a(t) (a callable giving a d-vector): velocity
    and displacement integrated from t = 0 with the trapezoidal rule on a grid of ``dt`` (cached,
    so each step adds only the new interval), e.g. the sudden stop of §5.5.1:
    ``acceleration_law(lambda t: [0.68 * t ** -0.11 if 0 < t < 1.98 else 0.0, 0.0], centre)``."""
    centre = np.asarray(centre, float)
    d = len(centre)
    cache = {"t": [0.0], "u": [np.zeros(d) if velocity0 is None else np.asarray(velocity0, float)], "x": [np.zeros(d)]}

    def acc(t):
        return np.asarray(acceleration(t), float).reshape(d)

    def advance(to):
        t, u, x = cache["t"], cache["u"], cache["x"]
        while t[-1] < to - 1e-15:
            t0 = t[-1]
            t1 = min(t0 + dt, to) if to - t0 < dt else t0 + dt
            a0, a1 = acc(max(t0, 1e-12)), acc(t1)
            u1 = u[-1] + 0.5 * (t1 - t0) * (a0 + a1)
            x1 = x[-1] + 0.5 * (t1 - t0) * (u[-1] + u1)
            t.append(t1)
            u.append(u1)
            x.append(x1)

    def law(t):
        advance(t)
        ts = cache["t"]
        k = int(np.searchsorted(ts, t, side="right")) - 1
        k = min(max(k, 0), len(ts) - 1)
        u = cache["u"][k]
        x = cache["x"][k] + u * (t - ts[k])
        return {"centre": (centre + x).tolist(), "velocity": u.tolist(), "acceleration": acc(max(t, 1e-12)).tolist()}

    return law


class Body:
    """One rigid body of a Simulation (``sim.bodies[NAME]``): its motion now and the fluid's load
    on it in the last step. Read-only views of the solver's state; ``set_motion`` replaces its law."""

    def __init__(self, sim, index: int, name: str, patches: list, centre0, frame_law=None, free=None):
        self._sim, self.index, self.name, self.patches = sim, index, name, list(patches)
        #: a free body's properties (free_body_properties: mass, inertia, ...), None for a prescribed one
        self.free = free
        self.centre0 = np.asarray(centre0, float)
        self._frame_law = frame_law  # the case is solved in this body's frame: its motion from the law

    @property
    def state(self) -> dict:
        """Everything at once: centre, rotation, angle (2D) / quaternion (3D), velocity,
        acceleration, angular_velocity, angular_acceleration, force, pressure_force, moment,
        wetted_area. A body that is the case's frame reports its motion in the world (its law)
        and the load on its walls at rest."""
        s = self._sim._solver.body_state(self.index)
        if self._frame_law is not None:
            loads = {k: s[k] for k in ("force", "pressure_force", "moment", "wetted_area", "name", "patches")}
            s = dict(self._frame_law(self._sim.time))
            s.update(loads)
        return s

    def to_world(self, points0) -> np.ndarray:
        """Points given at t = 0 (world coordinates then) where the body has carried them now (in
        the case's frame: a body that is the frame leaves them where they are)."""
        if self._frame_law is not None:
            return np.asarray(points0, float).reshape(-1, self._sim.dimensions)
        s = self.state
        p = np.asarray(points0, float).reshape(-1, self._sim.dimensions)
        R = np.asarray(s["rotation"])
        return (p - self.centre0) @ R.T + np.asarray(s["centre"])

    @property
    def position(self) -> np.ndarray:
        """Centre of gravity in the world, m."""
        return np.asarray(self.state["centre"])

    @property
    def angle(self) -> float:
        """2D: rotation from t = 0 about z, radians."""
        return float(self.state["angle"])

    @property
    def orientation(self):
        """2D: the angle (rad); 3D: the quaternion [w, x, y, z]."""
        s = self.state
        return float(s["angle"]) if self._sim.dimensions == 2 else np.asarray(s["quaternion"])

    @property
    def velocity(self) -> np.ndarray:
        return np.asarray(self.state["velocity"])

    @property
    def angular_velocity(self):
        w = self.state["angular_velocity"]
        return float(w) if self._sim.dimensions == 2 else np.asarray(w)

    @property
    def force(self) -> np.ndarray:
        """The fluid's force on the body in the last step, N (N/m in 2D): for a free body the load
        that moves it (its "loads" field), for a prescribed one the sum over its boundary points."""
        return np.asarray(self.state[self._load("force")])

    def _load(self, what: str) -> str:
        return f"surface_{what}" if self.free is not None and self.free["surface_loads"] else what

    @property
    def moment(self):
        """Its moment about the centre of gravity, N m (N m/m in 2D)."""
        m = self.state[self._load("moment")]
        return float(m) if self._sim.dimensions == 2 else np.asarray(m)

    def set_motion(self, law) -> None:
        """Replaces the body's law from the next step: a callable t -> dict (module docstring) or a
        _core.PrescribedMotion; the per-step callback may call it to drive the body from outside."""
        if self.free is not None:
            raise ValueError(f"body {self.name!r} is free (moved by its loads); only prescribed bodies take a motion")
        if self._frame_law is not None:
            raise ValueError(f"body {self.name!r} is the frame the case is solved in (frame \"body\"); its law "
                             "comes from the case")
        self._sim._solver.set_body_law(self.index, law, self.centre0.tolist())

    def row(self, time: float) -> list:
        """Its line of body_NAME.csv (BODY_COLUMNS)."""
        s = self.state
        c, u = list(s["centre"]), list(s["velocity"])
        f, m = list(s[self._load("force")]), s[self._load("moment")]
        if self._sim.dimensions == 2:
            return [time, *c, float(s["angle"]), *u, float(s["angular_velocity"]), *f, float(m)]
        return [time, *c, *s["quaternion"], *u, *s["angular_velocity"], *f, *m]

    def __repr__(self):
        return f"Body({self.name!r}, patches={self.patches}, position={self.position.tolist()})"
