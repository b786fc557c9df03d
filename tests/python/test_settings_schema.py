"""One settings schema: every numerical case field reaches the core's settings, every core
setting is either filled from a case field or listed as internal (settings.INTERNAL_SETTINGS),
the defaults are the core's, and the settings are typed."""
import copy
import json
import math

import numpy as np
import re

import pytest

import greenwater.case
from greenwater import _core
from greenwater.case import CASE_DEFAULTS, validate_case
from greenwater.settings import (CASE_FIELDS, DOMAIN_FIELDS, INTERNAL_SETTINGS, _CASE_OWN_DEFAULTS, case_default,
                                 solver_settings)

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
    ("pressure_solver", "wall_neumann"): "second_order",
    ("integration", "velocity"): 2,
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
    ("reordering", "radius"): 1.6,
    ("reordering", "min_pair_distance"): 0.5,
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
    ("reordering", "density_correction"): 0.5,
    ("divergence_damping", "sound_speed"): 12.0,
}
#: Case fields the Python layer consumes itself (set-up, output), never the core's settings.
PYTHON_ONLY = {("name",), ("description",), ("dimensions",), ("precision",), ("device",), ("end_time",),
               ("fluid", "flood_points"), ("fluid", "initial_velocity"), ("fluid", "initial_disorder"),
               ("fluid", "disorder_seed"), ("fluid", "settle"),
               ("output", "directory"), ("output", "interval"), ("output", "probes_every_step"),
               ("output", "checkpoint_interval"), ("statistics", "start"), ("statistics", "event_threshold")}


def case_fields():
    for section, fields in CASE_DEFAULTS.items():
        if section in ("patch", "tank", "waves", "relaxation_zone", "momentum_source"):  # physics, not solver settings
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
    assert set(ALTERNATIVES) == set(CASE_FIELDS) | set(DOMAIN_FIELDS)
    assert fields == set(ALTERNATIVES) | PYTHON_ONLY, fields ^ (set(ALTERNATIVES) | PYTHON_ONLY)


@pytest.mark.parametrize("path", sorted(ALTERNATIVES), ids=".".join)
def test_each_numerical_field_reaches_the_core(path):
    base = solver_settings(validate_case(copy.deepcopy(BASE)))
    changed = solver_settings(validate_case(with_field(path, ALTERNATIVES[path])))
    assert changed != base, f"{'.'.join(path)} does not change the solver settings"


def test_every_core_setting_has_a_case_field_or_is_internal():
    known = set(_core.SolverSettings.fields())
    from_case = {f.setting for f in CASE_FIELDS.values()} | {"domain"}
    assert known == from_case | set(INTERNAL_SETTINGS), known ^ (from_case | set(INTERNAL_SETTINGS))
    assert not from_case & set(INTERNAL_SETTINGS)
    assert len(known) == len(_core.SolverSettings.fields())  # no name twice


def test_the_defaults_are_the_cores():
    # a case that gives only the required fields runs with the core's default settings, except the
    # physical fields the case itself defines (spacing, fluid, gravity)
    case = validate_case(copy.deepcopy(BASE))
    settings, core = solver_settings(case), _core.SolverSettings()
    for path, field in CASE_FIELDS.items():
        if path in _CASE_OWN_DEFAULTS:
            continue
        node = case
        for k in path:
            node = node[k]
        assert node == case_default(*path), ".".join(path)
        assert getattr(settings, field.setting) == getattr(core, field.setting), ".".join(path)
    assert settings.domain is None and core.domain is None


def _written(x):
    """The ways the case docstring may write a default."""
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return {json.dumps(x), "None"} if x is None else {json.dumps(x)}
    forms = {repr(x), format(x, "g"), json.dumps(x)}
    return forms | {re.sub(r"e([-+])0(\d)", r"e\1\2", f) for f in forms}


def test_the_case_docstring_states_the_cores_defaults():
    doc = greenwater.case.__doc__
    for path in CASE_FIELDS:
        if path in _CASE_OWN_DEFAULTS:
            continue
        default = case_default(*path)
        match = re.search(r"^" + re.escape(".".join(path)) + r"\s(.*?)(?=^\S)", doc, re.S | re.M)
        assert match, f"{'.'.join(path)} is not in the case docstring's table"
        text = match.group(1)
        if default is None and "[" not in text:
            continue
        assert any(f"[{w}" in text for w in _written(default)), (".".join(path), default, text)


def test_settings_are_typed():
    s = _core.SolverSettings()
    with pytest.raises(TypeError):
        s.cfl = "fast"
    with pytest.raises(TypeError):
        s.solver = "cg"  # an enum, not a string
    with pytest.raises(TypeError):
        s.pbd_iterations = 1.5
    with pytest.raises(AttributeError):
        s.no_such_setting = 1
    s.solver = _core.KrylovMethod.cg
    s.sound_speed = None
    s.gravity = [0.0, -1.0]
    assert s.gravity == [0.0, -1.0, 0.0]
    assert s.solver == _core.KrylovMethod.cg and s.sound_speed is None
    s.domain = ([0, 0], [1, 2])
    assert s.domain == ([0.0, 0.0, 0.0], [1.0, 2.0, 0.0])


def test_core_settings_override_with_clear_errors():
    import greenwater as gw
    sim = gw.Simulation(copy.deepcopy(BASE), core_settings={"wall_clearance": 0.45})
    assert sim.settings.wall_clearance == 0.45
    with pytest.raises(ValueError, match="core_settings: unknown setting 'clearance'"):
        gw.Simulation(copy.deepcopy(BASE), core_settings={"clearance": 0.45})
    with pytest.raises(ValueError, match="core_settings.wall_clearance"):
        gw.Simulation(copy.deepcopy(BASE), core_settings={"wall_clearance": "near"})


def test_the_solver_resolves_the_unset_settings():
    import greenwater as gw
    sim = gw.Simulation(copy.deepcopy(BASE))
    assert sim.settings.positive_stencil == _core.PositiveStencil.none
    assert sim.settings.density_correction == 1.0 and sim.settings.density_source == 0.0
    z = np.asarray(sim.positions)[:, -1]
    assert sim.settings.sound_speed == pytest.approx(20 * math.sqrt(9.81 * (z.max() - z.min())), rel=1e-9)
    raw = copy.deepcopy(BASE)
    raw["free_surface"] = {"detect": False}
    confined = gw.Simulation(raw).settings
    assert confined.positive_stencil == _core.PositiveStencil.all and confined.density_source == 0.05
    assert confined.density_correction == 0.0
