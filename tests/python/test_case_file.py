"""The case file (thesis appendix J): defaults, the thesis's own example, and the error messages."""

import copy
import json

import numpy as np
import pytest

from greenwater.case import CaseError, load_case, validate_case


def case_2d(**changes):
    raw = {
        "dimensions": 2,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5, 0.2]]},
        "resolution": {"spacing": 0.01},
        "patches": {"tank": {"type": "solid", "geometry": "polyline",
                             "points": [[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]}},
    }
    raw.update(changes)
    return raw


def case_3d(**changes):
    raw = {
        "dimensions": 3,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[0.5, 0.5, 0.2]]},
        "resolution": {"spacing": 0.02},
        "patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [1, 1, 1]}},
    }
    raw.update(changes)
    return raw


# Appendix J's example (section 5.5.3, LNG tank), as the thesis prints it.
THESIS_EXAMPLE = {
    "description": "Sloshing in a swaying LNG tank",
    "dimensions": 2, "precision": "single", "device": "gpu", "gravity": [0, -9.81],
    "pressure_solver": {"solver": "qmr", "max_iterations": 200, "max_error": 1e-6},
    "integration": {"velocity": 2, "position": 2},
    "domain": {"min": [-2.2, -0.1], "max": [2.2, 3.0]},
    "resolution": {"spacing": 0.01, "compact_radius": 2.8},
    "fluid": {"density": 999, "viscosity": 1e-6, "flood_point": [0.0, 0.1]},
    "patches": {
        "water": {"type": "free_surface", "geometry": "polyline", "points": [[-10, 0.438], [10, 0.438]]},
        "tank": {"type": "solid", "geometry": "polyline",
                 "points": [[1.51, 0.0], [1.948, 0.438], [1.948, 1.859], [1.11, 2.697], [-1.11, 2.697],
                            [-1.948, 1.859], [-1.948, 0.438], [-1.51, 0.0], [1.51, 0.0]],
                 "oscillation": {"period": 3.25, "direction": [-0.1, 0]},
                 "probes": [[1.656, 0.152]]},
    },
}


def part(raw, section):
    """The section of ``raw``, added empty if missing."""
    return raw.setdefault(section, {})


def errors_of(raw, **kw):
    with pytest.raises(CaseError) as info:
        validate_case(raw, **kw)
    return info.value.errors


def test_minimal_2d_case_gets_every_default():
    c = validate_case(case_2d(), default_name="dam")
    assert c["name"] == "dam" and c["description"] == "" and c["dimensions"] == 2
    assert (c["precision"], c["device"], c["gravity"], c["end_time"]) == ("double", "cpu", [0.0, -9.81], None)
    assert c["fluid"] == {"density": 1000.0, "viscosity": 1e-6, "flood_points": [[0.5, 0.2]],
                          "initial_velocity": [0.0, 0.0], "initial_disorder": 0.0, "disorder_seed": 1, "settle": 0}
    assert c["pressure_solver"] == {"solver": "qmrcgstab", "max_iterations": 700, "max_error": 1e-6,
                                    "preconditioner": "auto", "positive_stencil": "auto", "wall_neumann": "taylor"}
    assert c["integration"] == {"velocity": 1, "position": 1, "time_step": {
        "mode": "adaptive", "fixed": None, "cfl": 1.8, "min_distance": 0.4, "wall_pairs": False, "max": None, "initial": None, "viscous": 0.25}}
    assert c["domain"] == {"min": None, "max": None}
    assert c["resolution"] == {"spacing": 0.01, "compact_radius": 2.4}
    assert c["reordering"] == {"iterations": 7, "radius": 2.0, "min_pair_distance": 0.6, "compression": 1.0, "velocity": "keep", "two_sided": False,
                                "density_correction": "auto"}
    assert c["free_surface"] == {"detect": True, "threshold": 0.5, "scan_radius": 0.8}
    assert c["divergence_damping"] == {"lambda_c": 1.0, "c_min": 0.3, "lambda_b": 0.25, "wall_layers": 1.0, "density_source": "auto",
                                        "sound_speed": "auto"}
    assert c["output"] == {"directory": None, "interval": None, "probes_every_step": True, "checkpoint_interval": None}
    assert c["statistics"] == {"start": 0.0, "event_threshold": None}
    assert c["patches"]["tank"] == {
        "type": "solid", "geometry": "polyline", "points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]],
        "closed": True, "translate": [0.0, 0.0], "rotate": None, "wall": "no_slip", "wall_velocity": [0.0, 0.0],
        "probes": [], "body": None, "centre_of_gravity": None, "velocity": None, "angular_velocity": None,
        "oscillation": None, "motion": None, "wavemaker": None, "frame": "inertial", "mass": None, "density": None, "inertia": None,
        "initial_velocity": None, "initial_angular_velocity": None, "degrees_of_freedom": None, "added_mass": "auto",
        "loads": "surface"}
    assert (c["probes"], c["probe_names"], c["wave_probes"], c["wave_probe_names"]) == ([], [], [], [])
    assert c["bodies"] == {} and c["probe_patches"] == []
    assert all(isinstance(x, float) for x in c["patches"]["tank"]["points"][1])


def test_minimal_3d_case_gets_every_default():
    c = validate_case(case_3d())
    assert c["name"] == "case" and c["gravity"] == [0.0, 0.0, -9.81]
    assert c["fluid"]["initial_velocity"] == [0.0, 0.0, 0.0]
    assert c["patches"]["tank"] == {"type": "solid", "geometry": "box", "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 1.0],
                                    "translate": [0.0, 0.0, 0.0], "rotate": None, "wall": "no_slip",
                                    "wall_velocity": [0.0, 0.0, 0.0], "probes": [], "body": None,
                                    "centre_of_gravity": None, "velocity": None, "angular_velocity": None,
                                    "oscillation": None, "motion": None, "wavemaker": None, "frame": "inertial", "mass": None,
                                    "density": None, "inertia": None, "initial_velocity": None,
                                    "initial_angular_velocity": None, "degrees_of_freedom": None,
                                    "added_mass": "auto", "loads": "surface"}


def test_validation_does_not_change_its_input():
    raw = case_2d(probes=[[0.1, 0.1]])
    before = copy.deepcopy(raw)
    validate_case(raw)
    assert raw == before


def test_thesis_example_validates():
    # the example asks for the GPU, which the flow solver does not run on: it runs on the CPU with a
    # warning (Simulation); its tank oscillates (the LNG case of §5.5.3)
    c = validate_case(copy.deepcopy(THESIS_EXAMPLE), default_name="lng_tank")
    assert c["name"] == "lng_tank" and c["precision"] == "single" and c["device"] == "gpu"
    assert c["fluid"]["flood_points"] == [[0.0, 0.1]] and "flood_point" not in c["fluid"]
    assert c["pressure_solver"]["solver"] == "tfqmr"  # the thesis's "qmr"
    assert c["resolution"]["compact_radius"] == 2.8
    assert c["patches"]["tank"]["closed"] and not c["patches"]["water"]["closed"]
    assert c["patches"]["water"]["wall"] is None
    assert c["bodies"]["tank"]["oscillation"] == {"period": 3.25, "direction": [-0.1, 0.0], "axis": 0.0, "damping": 0.0}
    assert c["probes"] == [[1.656, 0.152]] and c["probe_names"] == ["tank.p0"] and c["probe_patches"] == ["tank"]


def test_appendix_j_tank_is_an_open_box_patch():
    # the thesis's example names its walls "tank": the open box joins the patches as "open_tank"
    raw = copy.deepcopy(THESIS_EXAMPLE)
    raw["tank"] = {"min": [-2.5, -0.5], "max": [2.5, 3.5]}
    c = validate_case(raw)
    box = c["patches"]["open_tank"]
    assert box["type"] == "open" and box["geometry"] == "box"
    assert box["min"] == [-2.5, -0.5] and box["max"] == [2.5, 3.5]
    assert box["wall"] is None and c["patches"]["tank"]["type"] == "solid"
    c = validate_case(case_2d(patches={"walls": case_2d()["patches"]["tank"]}, tank={"min": [-1, -1], "max": [2, 2]}))
    assert c["patches"]["tank"]["type"] == "open"


def test_appendix_j_tank_errors_name_the_field():
    errors = errors_of(case_2d(tank={"min": [0, 0]}))
    assert "tank.max: required field is missing" in errors
    errors = errors_of(case_2d(tank={"min": [0, 0], "max": [1, -1]}))
    assert any(e.startswith("tank.max: must be greater than min") for e in errors), errors
    errors = errors_of(case_2d(tank={"min": [0, 0], "max": [1, 1], "faces": "all"}))
    assert any(e.startswith("tank.faces: unknown field") for e in errors), errors
    errors = errors_of(case_2d(tank={"min": [0, 0, 0], "max": [1, 1, 1]}))
    assert any(e.startswith("tank.min") for e in errors), errors


def test_patch_probes_follow_the_global_ones():
    raw = case_2d(probes=[[0.1, 0.1], [0.2, 0.1]], wave_probes=[[0.5, 0.0]])
    raw["patches"]["lid"] = {"type": "solid", "geometry": "polyline", "points": [[0, 1], [1, 1]],
                             "wall_velocity": [1, 0], "probes": [[0.5, 0.9]]}
    c = validate_case(raw)
    assert c["probes"] == [[0.1, 0.1], [0.2, 0.1], [0.5, 0.9]]
    assert c["probe_names"] == ["p0", "p1", "lid.p0"] and c["wave_probe_names"] == ["w0"]
    assert c["patches"]["lid"]["wall_velocity"] == [1.0, 0.0] and not c["patches"]["lid"]["closed"]


def test_optional_fields_are_normalised(tmp_path):
    (tmp_path / "hull.stl").write_text("solid empty\nendsolid empty\n")
    raw = case_3d(end_time=2, output={"directory": "out", "interval": 0.05})
    raw["integration"] = {"position": 3, "time_step": {"mode": "fixed", "fixed": 1e-3}}
    raw["patches"]["hull"] = {"type": "solid", "geometry": "mesh", "file": "hull.stl", "scale": 0.5,
                              "rotate": {"axis": [0, 0, 1], "angle": 90}, "wall": "free_slip"}
    c = validate_case(raw, base_dir=tmp_path)
    assert c["end_time"] == 2.0 and c["integration"]["time_step"]["fixed"] == 1e-3
    assert c["output"]["directory"] == str(tmp_path / "out")
    hull = c["patches"]["hull"]
    assert hull["file"] == str(tmp_path / "hull.stl") and hull["scale"] == 0.5
    assert hull["rotate"] == {"axis": [0.0, 0.0, 1.0], "angle": 90.0} and hull["wall"] == "free_slip"


@pytest.mark.parametrize("change, expected", [
    # missing required fields
    (lambda r: r.pop("dimensions"), "dimensions: required field is missing"),
    (lambda r: r["fluid"].pop("density"), "fluid.density: required field is missing"),
    (lambda r: r.pop("resolution"), "resolution.spacing: required field is missing"),
    (lambda r: r["patches"]["tank"].pop("geometry"), "patches.tank.geometry: required field is missing"),
    (lambda r: r["patches"]["tank"].update(type="free_surface"), "patches: at least one patch of type \"solid\""),
    (lambda r: part(r, "integration").update(time_step={"mode": "fixed"}), "integration.time_step.fixed: required"),
    # wrong types
    (lambda r: r["fluid"].update(density="1000"), "fluid.density: expected a number, got \"1000\""),
    (lambda r: part(r, "pressure_solver").update(max_iterations=10.5),
     "pressure_solver.max_iterations: expected an integer"),
    (lambda r: part(r, "output").update(probes_every_step=1), "output.probes_every_step: expected true or false"),
    (lambda r: part(r, "integration").update(time_step={"wall_pairs": "yes"}),
     "integration.time_step.wall_pairs: expected true or false"),
    (lambda r: part(r, "divergence_damping").update(sound_speed="fast"),
     "divergence_damping.sound_speed: expected a speed in m/s (>= 0, 0 for incompressible) or \"auto\", got \"fast\""),
    (lambda r: part(r, "divergence_damping").update(sound_speed=-1),
     "divergence_damping.sound_speed: must be >= 0"),
    (lambda r: r["fluid"].update(viscosity=float("nan")), "fluid.viscosity: expected a finite number"),
    (lambda r: r.update(fluid=3), "fluid: expected an object"),
    # out of range
    (lambda r: r["resolution"].update(spacing=0), "resolution.spacing: must be > 0"),
    (lambda r: r["resolution"].update(compact_radius=6), "resolution.compact_radius: must be > 1 and <= 5"),
    (lambda r: part(r, "pressure_solver").update(max_error=1), "pressure_solver.max_error: must be > 0 and < 1"),
    (lambda r: part(r, "integration").update(velocity=4),
     "integration.velocity: expected 1 (BDF1), 2 (BDF2), 3 (BDFA)"),
    (lambda r: r.update(dimensions=4), "dimensions: expected 2 (2D), 3 (3D), got 4"),
    (lambda r: r.update(precision="half"), "precision: expected one of \"single\", \"double\""),
    (lambda r: r.update(domain={"min": [0, 0], "max": [1, -1]}),
     "domain.max: must be greater than domain.min"),
    # wrong vector lengths
    (lambda r: r["patches"]["tank"]["points"].insert(3, [1, 1, 0]),
     "patches.tank.points[3]: expected 2 coordinates (dimensions = 2), got 3"),
    (lambda r: r.update(gravity=[0, 0, -9.81]), "gravity: expected 2 coordinates (dimensions = 2), got 3"),
    (lambda r: r.update(probes=[0.5, 0.5]), "probes: expected a list of points"),
    # unknown keys, with a suggestion
    (lambda r: r["fluid"].update(densty=1), "fluid.densty: unknown field; did you mean 'density'?"),
    (lambda r: r["patches"]["tank"].update(pionts=[]), "patches.tank.pionts: unknown field; did you mean 'points'?"),
    (lambda r: r.update(resolutoin={}), "resolutoin: unknown field; did you mean 'resolution'?"),
    (lambda r: part(r, "pressure_solver").update(solver="bicgstb"), "pressure_solver.solver: expected one of"),
    # geometry against dimensions and patch kind
    (lambda r: r["patches"].update(t={"type": "solid", "geometry": "triangle", "points": [[0, 0]] * 3}),
     "patches.t.geometry: 'triangle' is not available in 2D; use 'polyline' or 'box'"),
    (lambda r: r["patches"]["tank"].update(min=[0, 0]), "patches.tank.min: not used by geometry 'polyline'"),
    (lambda r: r["patches"]["tank"].update(points=[[0, 0]]), "patches.tank.points: expected at least 2 points"),
    (lambda r: r["patches"].update(w={"type": "free_surface", "geometry": "box", "min": [0, 0], "max": [1, 1],
                                      "wall": "no_slip"}), "patches.w.wall: only solid patches have walls"),
    # both spellings of the flood points
    (lambda r: r["fluid"].update(flood_point=[0.5, 0.2]), "fluid.flood_point: give either flood_point"),
    (lambda r: r["fluid"].update(flood_points=[[5, 5]]) or r.update(domain={"max": [2, 2]}),
     "fluid.flood_points[0]: [5.0, 5.0] lies outside the domain box"),
])
def test_each_error_names_its_field(change, expected):
    raw = case_2d()
    change(raw)
    errors = errors_of(raw)
    assert any(e.startswith(expected) for e in errors), errors


@pytest.mark.parametrize("patch, expected", [
    ({"type": "solid", "geometry": "polyline", "points": [[0, 0, 0], [1, 0, 0]]},
     "patches.p.geometry: 'polyline' is not available in 3D"),
    ({"type": "solid", "geometry": "quad", "points": [[0, 0, 0], [1, 0, 0], [1, 1, 0]]},
     "patches.p.points: expected exactly 4 points, got 3"),
    ({"type": "solid", "geometry": "mesh"}, "patches.p.file: required for geometry 'mesh'"),
    ({"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [1, 1, 1],
      "rotate": {"axis": [0, 0, 0], "angle": 1}},
     "patches.p.rotate.axis: must be non-zero"),
    ({"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [1, 1, 1], "rotate": 30},
     "patches.p.rotate: expected {\"axis\": [x, y, z], \"angle\": degrees} (3D)"),
])
def test_3d_patch_errors(patch, expected):
    raw = case_3d()
    raw["patches"]["p"] = patch
    errors = errors_of(raw)
    assert any(e.startswith(expected) for e in errors), errors


def test_missing_mesh_file_names_the_path_it_looked_at(tmp_path):
    raw = case_3d()
    raw["patches"]["hull"] = {"type": "solid", "geometry": "mesh", "file": "meshes/hull.stl"}
    errors = errors_of(raw, base_dir=tmp_path)
    assert errors == [f"patches.hull.file: file not found: {tmp_path / 'meshes' / 'hull.stl'} "
                      "(relative paths start at the case file's folder)"]


def test_every_error_is_reported_at_once():
    raw = case_2d(precision="float", gravity=[0, -9.81, 0])
    raw["fluid"].pop("viscosity")
    raw["resolution"]["spacing"] = -0.01
    raw["patches"]["tank"]["typ"] = "solid"
    with pytest.raises(CaseError) as info:
        validate_case(raw)
    lines = str(info.value).splitlines()
    assert len(lines) == 5 == len(info.value.errors)
    for path in ("precision", "gravity", "fluid.viscosity", "resolution.spacing", "patches.tank.typ"):
        assert any(line.startswith(path + ":") for line in lines), lines


def test_load_case_reads_a_file_and_names_it(tmp_path):
    path = tmp_path / "dam_break.json"
    path.write_text(json.dumps(case_2d()))
    c = load_case(path)
    assert c["name"] == "dam_break"

    path.write_text(json.dumps(case_2d(resolution={"spacing": "fine"})))
    with pytest.raises(CaseError) as info:
        load_case(path)
    assert str(info.value) == f"{path}: resolution.spacing: expected a number, got \"fine\""


def test_load_case_reports_json_syntax_errors_with_their_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "dimensions": 2,\n  "fluid": {"density": 1000,}\n}\n')
    with pytest.raises(CaseError) as info:
        load_case(path)
    message = str(info.value)
    assert message.startswith(f"{path}: line 3, column ") and "invalid JSON" in message


def test_load_case_reports_keys_given_twice(tmp_path):
    path = tmp_path / "twice.json"
    path.write_text(json.dumps(case_2d())[:-1] + ', "dimensions": 2}')
    with pytest.raises(CaseError, match="dimensions: given more than once"):
        load_case(path)


def test_positive_stencil_choice_names_the_field():
    raw = case_2d()
    raw["pressure_solver"] = {"positive_stencil": "everywhere"}
    errors = errors_of(raw)
    assert any(e.startswith("pressure_solver.positive_stencil") and "all" in e for e in errors), errors
    raw["pressure_solver"] = {"positive_stencil": "next_to_dirichlet"}
    assert validate_case(raw)["pressure_solver"]["positive_stencil"] == "next_to_dirichlet"


def test_wall_pairs_reach_the_solver_settings():
    from greenwater.settings import solver_settings
    assert solver_settings(validate_case(case_2d())).time_step_wall_pairs is False
    raw = case_2d()
    part(raw, "integration").update(time_step={"wall_pairs": True})
    assert solver_settings(validate_case(raw)).time_step_wall_pairs is True


def test_sound_speed_reaches_the_solver():
    # "auto" leaves the setting unset and the solver resolves it from the flood-filled fluid:
    # 20 sqrt(g H), H the fluid's extent along gravity; a number (0: incompressible) is passed as
    # given; no gravity gives 0
    import math
    import greenwater as gw
    from greenwater.settings import solver_settings
    assert solver_settings(validate_case(case_2d())).sound_speed is None
    raw = case_2d()
    part(raw, "divergence_damping").update(sound_speed=12.5)
    assert solver_settings(validate_case(raw)).sound_speed == 12.5
    assert gw.Simulation(dict(raw, resolution={"spacing": 0.05}), name="given").sound_speed == 12.5
    # the whole 1 m tank flooded at 50 mm (400 points; the height, and so c_S, does not depend on
    # the spacing): the 10 mm of case_2d() give 10 000 points and take most of this test's time
    coarse = case_2d(resolution={"spacing": 0.05})
    coarse["patches"]["tank"]["points"] = [[0, 0], [1, 0], [1, 0.5], [0, 0.5], [0, 0]]  # extents differ per axis
    for gravity, axis in (([0.0, -9.81], 1), ([-9.81, 0.0], 0)):
        sim = gw.Simulation(coarse, name="auto", gravity=gravity)
        z = np.asarray(sim.positions, float)[:, axis]
        assert sim.sound_speed == pytest.approx(20 * math.sqrt(9.81 * (z.max() - z.min())), rel=1e-12)
    assert gw.Simulation(coarse, name="still", gravity=[0.0, 0.0]).sound_speed == 0.0
    sim = gw.Simulation(coarse, name="auto")
    assert sim.summary(1.0, 0)["sound_speed"] == sim.sound_speed
    sim.step()
    assert 0 <= sim.summary(1.0, 1)["max_speed_over_sound_speed"] < 0.1  # released from rest
