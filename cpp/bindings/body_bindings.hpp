// Moving bodies across the binding: _core.PrescribedMotion{2,3} (the appendix J motion laws,
// evaluated in C++ without the GIL) and a Python callable as a MotionLaw (body_bindings.cpp);
// the solver's add_body / body_state use these (solver_bindings.cpp).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "greenwater/solver/fluid_solver.hpp"
#include "greenwater/solver/free_body.hpp"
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

/// A free body's properties from Python: mass, inertia (2D: a number; 3D: a 3 x 3 matrix), the
/// centre of gravity at t = 0, which degrees of freedom are free (Dim translations, then the
/// rotations: 1 in 2D, 3 in 3D), the added mass of the coupling (< 0: automatic) and which load
/// moves it (true: the integral over its geometry; false: the sum over its boundary points).
template <int Dim>
FreeBodyProperties<Dim> free_body_of(double mass, const py::object& inertia, const py::object& centre,
                                     const std::vector<bool>& free, double added_mass, bool surface_loads);

/// An angular quantity from Python: a number in 2D, 3 numbers in 3D.
template <int Dim>
Curl<Dim, double> angular_value(const py::object& w, const char* what);

/// A body's state as a dict: name, patches, centre, angle (2D, rad) or quaternion (3D, w x y z),
/// rotation (matrix), velocity, acceleration, angular_velocity, angular_acceleration, force,
/// moment, pressure_force, wetted_area, surface_force, surface_moment, surface_wetted_area.
template <int Dim>
py::dict body_state_dict(const BodyState<Dim>& s);

}  // namespace gw::bindings
