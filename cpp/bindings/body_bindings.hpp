// Moving bodies across the binding: _core.PrescribedMotion{2,3} (the appendix J motion laws,
// evaluated in C++ without the GIL) and a Python callable as a MotionLaw (body_bindings.cpp);
// the solver's add_body / body_state use these (solver_bindings.cpp).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/prescribed_motion.hpp"

namespace gw::bindings {

namespace py = pybind11;

/// `law`: a _core.PrescribedMotion{Dim} (copied, evaluated in C++), or a Python callable
/// t -> dict with "centre" (the reference point in the world), "rotation" (2D: angle in radians;
/// 3D: a 3 x 3 matrix), "velocity", "acceleration", "angular_velocity", "angular_acceleration"
/// (missing ones: zero; no "centre": `centre0`; no "rotation": none). The callable is called
/// once per step with the GIL taken.
template <int Dim>
MotionLaw<Dim> motion_law_of(const py::object& law, const Vec<Dim, double>& centre0);

/// A body's state as a dict: name, patches, centre, angle (2D, rad) or quaternion (3D, w x y z),
/// rotation (matrix), velocity, acceleration, angular_velocity, angular_acceleration, force,
/// moment, pressure_force, wetted_area.
template <int Dim>
py::dict body_state_dict(const BodyState<Dim>& s);

}  // namespace gw::bindings
