"""The one settings schema: how the case file's numerical fields fill the core's settings.

The numerical defaults live in one place, the C++ struct ``SolverSettings``
(cpp/include/greenwater/solver/solver_settings.hpp), bound as ``greenwater._core.SolverSettings``:
a new object holds them. :data:`CASE_FIELDS` maps every case field that the core reads onto
one setting, with the conversion each way (the case file's "auto" is the setting left unset,
``None``, which the solver resolves from the initial state); ``case.py`` takes these fields'
defaults from :func:`case_default`. :data:`INTERNAL_SETTINGS` lists, with the reason, the
settings that have no case field. ``tests/python/test_settings_schema.py`` checks that the two
cover every setting.

Scripts that study an internal setting pass ``core_settings={"name": value}`` to
:class:`greenwater.Simulation`; nothing patches this module.
"""

from __future__ import annotations

import math
from typing import Any, Callable, NamedTuple

from greenwater import _core


def _same(x):
    return x


def _by_name(enum) -> tuple[Callable, Callable]:
    """Case string <-> core enum member (by the member's name)."""
    return (lambda name: enum.__members__[name]), (lambda member: member.name)


def _auto(to_core=_same, to_case=_same) -> tuple[Callable, Callable]:
    """The case's "auto" <-> the setting left unset (None)."""
    return ((lambda x: None if x == "auto" else to_core(x)),
            (lambda v: "auto" if v is None else to_case(v)))


class Field(NamedTuple):
    """One case field's setting and the conversions case value -> setting and back."""

    setting: str
    to_core: Callable[[Any], Any] = _same
    to_case: Callable[[Any], Any] = _same


def _preconditioner():
    to_core, to_case = _by_name(_core.Preconditioner)
    return (lambda x: to_core("automatic" if x == "auto" else x),
            lambda v: "auto" if v == _core.Preconditioner.automatic else to_case(v))


#: Case field (dotted path as a tuple) -> setting.
CASE_FIELDS: dict[tuple, Field] = {
    ("gravity",): Field("gravity", list),
    ("fluid", "density"): Field("density"),
    ("fluid", "viscosity"): Field("viscosity"),
    ("resolution", "spacing"): Field("spacing"),
    ("resolution", "compact_radius"): Field("compact_radius"),
    ("integration", "velocity"): Field("velocity_scheme", _core.VelocityScheme, lambda v: int(v.value)),
    ("integration", "position"): Field("position_order"),
    ("integration", "time_step", "mode"): Field("fixed_time_step", lambda m: m == "fixed",
                                                lambda b: "fixed" if b else "adaptive"),
    ("integration", "time_step", "fixed"): Field("time_step", lambda x: x or 0.0, lambda x: x or None),
    ("integration", "time_step", "cfl"): Field("cfl"),
    ("integration", "time_step", "min_distance"): Field("min_distance"),
    ("integration", "time_step", "wall_pairs"): Field("time_step_wall_pairs"),
    ("integration", "time_step", "viscous"): Field("viscous_safety"),
    ("integration", "time_step", "max"): Field("max_time_step", lambda x: math.inf if x is None else x,
                                               lambda x: None if math.isinf(x) else x),
    ("integration", "time_step", "initial"): Field("initial_time_step", lambda x: x or 0.0, lambda x: x or None),
    ("pressure_solver", "solver"): Field("solver", *_by_name(_core.KrylovMethod)),
    ("pressure_solver", "max_iterations"): Field("max_iterations"),
    ("pressure_solver", "max_error"): Field("max_error"),
    ("pressure_solver", "preconditioner"): Field("preconditioner", *_preconditioner()),
    ("pressure_solver", "positive_stencil"): Field("positive_stencil", *_auto(*_by_name(_core.PositiveStencil))),
    ("pressure_solver", "wall_neumann"): Field("wall_neumann", *_by_name(_core.NeumannForm)),
    ("divergence_damping", "lambda_c"): Field("lambda_c"),
    ("divergence_damping", "c_min"): Field("c_min"),
    ("divergence_damping", "lambda_b"): Field("lambda_b"),
    ("divergence_damping", "wall_layers"): Field("wall_damping_layers"),
    ("divergence_damping", "density_source"): Field("density_source", *_auto(float)),
    ("divergence_damping", "sound_speed"): Field("sound_speed", *_auto(float)),
    ("free_surface", "detect"): Field("detect_free_surface"),
    ("free_surface", "threshold"): Field("free_surface_threshold"),
    ("free_surface", "scan_radius"): Field("scan_radius"),
    ("reordering", "iterations"): Field("pbd_iterations"),
    ("reordering", "radius"): Field("pbd_radius"),
    ("reordering", "min_pair_distance"): Field("pbd_min_pair"),
    ("reordering", "compression"): Field("compression"),
    ("reordering", "velocity"): Field("pbd_velocity", *_by_name(_core.PbdVelocity)),
    ("reordering", "two_sided"): Field("pbd_two_sided"),
    ("reordering", "density_correction"): Field("density_correction", *_auto(float)),
}

#: The removal box: domain.min and domain.max together fill the one setting ``domain``.
DOMAIN_FIELDS = (("domain", "min"), ("domain", "max"))

#: Settings with no case field, kept at the core's defaults, and why.
INTERNAL_SETTINGS = {
    "density_correction_tolerance": "relative residual of the density correction's solve; it takes a fraction out per step",
    "max_growth": "dt grows by at most 1.25 per step: keeps BDF2's step ratio bounded",
    "diagonal_shift": "eps_ii of §3.6.2, only fixes a singular system's constant",
    "lambda_laplacian": "lambda_L of (3.59), 1: the thesis's Neumann rows",
    "free_surface_offset": "the surface lies Delta/2 beyond the outermost points (each stands for a cell)",
    "projection_distance": "fluid points within Delta of a wall get a boundary point",
    "merge_distance": "boundary points closer than 0.3 Delta to an earlier one are dropped",
    "wall_clearance": "fluid points are kept 0.48 Delta off walls (docs/decisions/003-wall-clearance-and-wall-constraint.md)",
    "pbd_relaxation": "eps_P of (3.96)",
    "gradient_resolution": "no pressure force across directions a stencil does not resolve",
}

#: Case fields whose defaults are not the core's: required, or depending on ``dimensions``.
_CASE_OWN_DEFAULTS = {("gravity",), ("fluid", "density"), ("fluid", "viscosity"), ("resolution", "spacing")}


def case_default(*path):
    """The default of a case field the core reads, in the case file's terms (from the core's defaults)."""
    if path in _CASE_OWN_DEFAULTS:
        raise KeyError(f"{'.'.join(path)} has no core default")
    field = CASE_FIELDS[path]
    return field.to_case(getattr(_core.SolverSettings(), field.setting))


def _get(case: dict, path: tuple):
    node = case
    for k in path:
        node = node[k]
    return node


def solver_settings(case: dict, core_settings: dict | None = None) -> "_core.SolverSettings":
    """The core solver's settings from a validated case, then ``core_settings`` (setting name ->
    value, for research on the internal settings) applied over them."""
    s = _core.SolverSettings()
    for path, field in CASE_FIELDS.items():
        setattr(s, field.setting, field.to_core(_get(case, path)))
    lo, hi = (_get(case, p) for p in DOMAIN_FIELDS)
    if lo is not None and hi is not None:
        s.domain = (list(lo), list(hi))
    for name, value in (core_settings or {}).items():
        if name not in _core.SolverSettings.fields():
            raise ValueError(f"core_settings: unknown setting '{name}'; known: {', '.join(_core.SolverSettings.fields())}")
        members = getattr(type(getattr(s, name)), "__members__", None)
        if members is not None and isinstance(value, str):  # an enum setting given by its name
            if value not in members:
                raise ValueError(f"core_settings.{name}: expected one of {', '.join(members)}, got {value!r}")
            value = members[value]
        try:
            setattr(s, name, value)
        except TypeError:
            raise ValueError(f"core_settings.{name}: {value!r} has the wrong type for this setting "
                             f"(its default is {getattr(_core.SolverSettings(), name)!r})") from None
    return s
