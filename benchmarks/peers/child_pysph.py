"""One PySPH 1.0b2 run (WCSPH or EDAC) in its own process, set up here rather than through the
installed ``pysph.examples.dam_break_2d``.

That example builds its particle arrays with the module-level h = 0.039 and m = 0.9 (the values
for its default dx = 0.03) whatever ``--dx`` says, and segfaults at dx = 0.01. Here every array
gets m = dx^2 rho0 and h = 1.3 dx. The schemes and their parameters are the example's:

* WCSPH (``pysph.sph.scheme.WCSPHScheme``): Tait equation of state, gamma = 7,
  c0 = 10 sqrt(2 g H) (H the column height), Monaghan artificial viscosity alpha = 0.1, beta = 0,
  the Hughes-Graham boundary correction, h updated from the density; Wendland quintic kernel,
  predictor-evaluate-corrector integrator, adaptive time step from dt0 = 0.125 h / c0 with
  50 damped start-up steps.
* EDAC (``pysph.sph.wc.edac.EDACScheme``, Ramachandran & Puri 2019): the same c0, nu = 0,
  background pressure 0, pressure clamped at zero; quintic spline kernel, fixed
  dt = 0.125 h / c0.

Particles: the fluid on the lattice (i + 1/2) dx inside the column (a column a wide at a/50 holds
50 x 100 particles); the tank as 4 layers of wall particles outside [0, W] x [0, H] at the same
pitch (the quintic spline reaches 3 h = 3.9 dx). OpenMP through compyle's ``--openmp`` (the
thread count from OMP_NUM_THREADS). Set-up time (``Application.setup``) includes generating and
compiling the equations' code unless PySPH's cache (~/.pysph/source) already holds it. Sensor
pressure: the fluid particles' ``p`` [Pa], kernel-weighted as in ``peer_common``.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_common as pc  # noqa: E402


def lattice(x0, x1, y0, y1, dx):
    xs = np.arange(x0 + 0.5 * dx, x1 - 1e-9 * dx, dx)
    ys = np.arange(y0 + 0.5 * dx, y1 - 1e-9 * dx, dx)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    return X.ravel(), Y.ravel()


def tank_particles(W, H, dx, layers=4):
    """Wall particles in `layers` rows outside the box [0, W] x [0, H] (floor, side walls, roof
    and corners), on the same lattice as the fluid."""
    L = layers * dx
    X, Y = lattice(-L, W + L, -L, H + L, dx)
    outside = (X < 0) | (X > W) | (Y < 0) | (Y > H)
    return X[outside], Y[outside]


def main():
    spec = pc.load_spec()
    rec = pc.Recorder(spec)
    work = rec.work
    scheme_name = spec["variant_method"]  # "wcsph" | "edac"

    from pysph.base.kernels import QuinticSpline, WendlandQuintic
    from pysph.base.utils import get_particle_array
    from pysph.solver.application import Application
    from pysph.sph.scheme import WCSPHScheme
    from pysph.sph.wc.edac import EDACScheme

    dx = float(spec["spacing"])
    rho0 = float(spec["density"])
    g = float(spec["gravity"])
    W, H = spec["tank"]
    cw, ch = spec["column"]
    hdx = 1.3
    h = hdx * dx
    m = dx * dx * rho0
    c0 = 10.0 * math.sqrt(2.0 * g * ch)
    dt0 = 0.125 * h / c0
    tf = float(spec["end_time"])
    want_p = spec["case"] == "lobovsky"
    state = {"stop": False}

    class Case(Application):
        def create_scheme(self):
            if scheme_name == "wcsph":
                return WCSPHScheme(["fluid"], ["boundary"], dim=2, rho0=rho0, c0=c0, h0=h, hdx=hdx,
                                   gy=-g, alpha=0.1, beta=0.0, gamma=7.0, hg_correction=True, update_h=True)
            return EDACScheme(fluids=["fluid"], solids=["boundary"], dim=2, c0=c0, nu=0.0, rho0=rho0,
                              h=h, pb=0.0, gy=-g, eps=0.0, clamp_p=True)

        def configure_scheme(self):
            if scheme_name == "wcsph":
                from pysph.sph.integrator import PECIntegrator
                self.scheme.configure(h0=h, hdx=hdx)
                self.scheme.configure_solver(kernel=WendlandQuintic(dim=2), integrator_cls=PECIntegrator,
                                             adaptive_timestep=True, n_damp=50, fixed_h=False, dt=dt0, tf=tf,
                                             pfreq=10**9)
            else:
                self.scheme.configure(h=h)
                self.scheme.configure_solver(kernel=QuinticSpline(dim=2), dt=dt0, tf=tf, pfreq=10**9)

        def create_particles(self):
            xf, yf = lattice(0.0, cw, 0.0, ch, dx)
            xt, yt = tank_particles(W, H, dx)
            fluid = get_particle_array(name="fluid", x=xf, y=yf, h=h, m=m, rho=rho0)
            boundary = get_particle_array(name="boundary", x=xt, y=yt, h=h, m=m, rho=rho0)
            self.scheme.setup_properties([fluid, boundary])
            return [fluid, boundary]

        def post_step(self, solver):
            # called after the integrator's step, before the solver adds dt to t
            t = solver.t + solver.dt
            steps = solver.count + 1
            if rec.loop_start is None:
                rec.start_loop(solver.t, solver.count)
            if rec.due(t) or t >= tf - 1e-12:
                fl = self.particles[0]
                x = np.column_stack([fl.x, fl.y])
                unstable = rec.sample(t, x, np.asarray(fl.p) if want_p else None)
                if unstable and not state["stop"]:
                    state["stop"] = True
                    solver.max_steps = steps  # a blown-up run is not worth finishing
            state["t"], state["steps"] = t, steps

    argv = ["--openmp", "-q", "--disable-output", "-d", os.path.join(work, "pysph_output"), "--tf", repr(tf)]
    app = Case()
    state.update(t=0.0, steps=0)
    error = None
    try:
        app.setup(argv)
        n = len(app.particles[0].x)
        rec.setup_done(n, {"scheme": scheme_name, "c0": c0, "h": h, "m": m, "dt0": dt0, "hdx": hdx,
                           "boundary_particles": len(app.particles[1].x), "argv": argv},
                       note="set-up includes generating and compiling the equations unless cached")
        app.solve()
    except Exception as e:  # noqa: BLE001 - reported in the record
        error = pc.error_text(e)
    if rec.particles is None:
        rec.setup_done(0, note="set-up failed")
    if rec.loop_start is None:
        rec.start_loop(0.0, 0)
    if state["stop"] and error is None:
        error = f"stopped: unstable at t = {rec.first_unstable_time}"
    rec.finish(state["t"], state["steps"], error)


if __name__ == "__main__":
    main()
