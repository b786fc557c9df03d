"""One settings schema: every numerical case field reaches the core's settings, and every core
setting is either filled from a case field or listed as internal (simulation.INTERNAL_SETTINGS)."""
import copy

import pytest

from greenwater import _core
from greenwater.case import CASE_DEFAULTS, validate_case
from greenwater.simulation import INTERNAL_SETTINGS, solver_settings

BASE = {
    "dimensions": 2, "end_time": 1.0,
    "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5, 0.5]]},
    "resolution": {"spacing": 0.1},
    "patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [1, 1]}},
}

#: Another valid value of every case field that the core reads.
ALTERNATIVES = {
    ("gravity",): [0, -1.0],
    ("fluid", "density"): 998,
    ("fluid", "viscosity"): 1e-3,
    ("pressure_solver", "solver"): "bicgstab",
    ("pressure_solver", "max_iterations"): 50,
    ("pressure_solver", "max_error"): 1e-4,
    ("pressure_solver", "preconditioner"): "amg",
    ("pressure_solver", "positive_stencil"): "next_to_dirichlet",
    ("integration", "velocity"): 1,
    ("integration", "position"): 3,
    ("integration", "time_step", "mode"): ("fixed", {"fixed": 1e-3}),
    ("integration", "time_step", "fixed"): ("fixed", {"mode": "fixed"}),
    ("integration", "time_step", "cfl"): 0.5,
    ("integration", "time_step", "min_distance"): 0.2,
    ("integration", "time_step", "wall_pairs"): True,
    ("integration", "time_step", "max"): 1e-2,
    ("integration", "time_step", "initial"): 1e-4,
    ("integration", "time_step", "viscous"): 0.5,
    ("domain", "min"): ("box", None),
    ("domain", "max"): ("box", None),
    ("resolution", "spacing"): 0.05,
    ("resolution", "compact_radius"): 3.0,
    ("reordering", "iterations"): 3,
    ("reordering", "radius"): 2.0,
    ("reordering", "compression"): 0.9,
    ("reordering", "velocity"): "take_back",
    ("reordering", "two_sided"): True,
    ("free_surface", "detect"): False,
    ("free_surface", "threshold"): 0.4,
    ("free_surface", "scan_radius"): 0.7,
    ("divergence_damping", "lambda_c"): 0.5,
    ("divergence_damping", "c_min"): 0.1,
    ("divergence_damping", "lambda_b"): 0.5,
    ("divergence_damping", "wall_layers"): 2.0,
    ("divergence_damping", "density_source"): 0.1,
    ("divergence_damping", "sound_speed"): 12.0,
}
#: Case fields the Python layer consumes itself (set-up, output), never the core's settings.
PYTHON_ONLY = {("name",), ("description",), ("dimensions",), ("precision",), ("device",), ("end_time",),
               ("fluid", "flood_points"), ("fluid", "initial_velocity"),
               ("output", "directory"), ("output", "interval"), ("output", "probes_every_step")}


def case_fields():
    for section, fields in CASE_DEFAULTS.items():
        if section == "patch":
            continue
        for name in fields:
            yield tuple(section.split(".")) + (name,) if section else (name,)


def with_field(path, value):
    raw = copy.deepcopy(BASE)
    extra = {}
    if isinstance(value, tuple):
        tag, extra = value
        if tag == "box":
            raw["domain"] = {"min": [-1, -1], "max": [2, 2]}
            return raw
        value = tag if path[-1] == "mode" else 1e-3
    node = raw
    for k in path[:-1]:
        node = node.setdefault(k, {})
    node[path[-1]] = value
    node.update(extra or {})
    return raw


def test_every_case_field_is_accounted_for():
    fields = set(case_fields())
    assert fields == set(ALTERNATIVES) | PYTHON_ONLY, fields ^ (set(ALTERNATIVES) | PYTHON_ONLY)


@pytest.mark.parametrize("path", sorted(ALTERNATIVES), ids=".".join)
def test_each_numerical_field_reaches_the_core(path):
    base = solver_settings(validate_case(copy.deepcopy(BASE)))
    changed = solver_settings(validate_case(with_field(path, ALTERNATIVES[path])))
    assert changed != base, f"{'.'.join(path)} does not change the solver settings"
    assert set(changed) <= set(_core.solver_setting_names())


def test_every_core_setting_has_a_case_field_or_is_internal():
    full = with_field(("domain", "min"), ("box", None))
    full["divergence_damping"] = {"sound_speed": 12.0}
    from_case = set(solver_settings(validate_case(full)))
    known = set(_core.solver_setting_names())
    assert known == from_case | set(INTERNAL_SETTINGS), known ^ (from_case | set(INTERNAL_SETTINGS))
    assert not from_case & set(INTERNAL_SETTINGS)
