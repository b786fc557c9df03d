"""The initial fill holds the volume the patches enclose (initial_fill.py): within half a lattice
cell for a free surface at any height, unchanged where the surface lies on a lattice face."""
import json

import numpy as np
import pytest

import greenwater as gw


def tank(d, level, spacing=0.02):
    if d == 2:
        return dict(dimensions=2, fluid={"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.05]]},
                    resolution={"spacing": spacing}, end_time=0.01,
                    patches={"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [0.4, 0.3]},
                             "surface": {"type": "free_surface", "geometry": "polyline",
                                         "points": [[-0.1, level], [0.5, level]]}}), 0.4 * level
    corners = [[-0.1, -0.1, level], [0.5, -0.1, level], [0.5, 0.3, level], [-0.1, 0.3, level]]
    return dict(dimensions=3, fluid={"density": 1000, "viscosity": 1e-6, "flood_points": [[0.1, 0.1, 0.05]]},
                resolution={"spacing": spacing}, end_time=0.01,
                patches={"tank": {"type": "solid", "geometry": "box", "min": [0, 0, 0], "max": [0.4, 0.2, 0.3]},
                         "surface": {"type": "free_surface", "geometry": "quad", "points": corners}}), 0.4 * 0.2 * level


@pytest.mark.parametrize("d", [2, 3])
@pytest.mark.parametrize("level", [0.15, 0.155, 0.1437, 0.161])
def test_the_fill_holds_the_enclosed_volume(d, level):
    # the lattice alone holds whole layers: 0.15 m at 0.02 m gave 0.14 m (7 of 7.5 layers)
    case, exact = tank(d, level)
    sim = gw.Simulation(case, name="fill")
    cell = 0.02 ** d
    assert sim.fill["volume_requested"] == pytest.approx(exact, rel=1e-9)
    assert abs(sim.fill["volume_filled"] - exact) <= 0.5 * cell + 1e-12
    assert sim.fill["volume_filled"] == pytest.approx(sim.initial_points * cell)
    assert sim.fill["volume_filled"] == pytest.approx(sim.fluid_volume(), rel=1e-9)
    # the points the match adds lie in the layer just above the lattice's fill, inside the tank
    top = np.asarray(sim.positions)[:, -1].max()
    assert top < level + 0.5 * 0.02 + 1e-9


@pytest.mark.parametrize("d", [2, 3])
def test_a_surface_on_a_lattice_face_keeps_the_lattice(d):
    case, exact = tank(d, 0.14)
    sim = gw.Simulation(case, name="fill")
    assert sim.fill["points_added"] == 0
    assert sim.initial_points == round(exact / 0.02 ** d)


def test_the_fill_is_reported(tmp_path, capsys):
    from greenwater.cli import main
    case, exact = tank(2, 0.15)
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case))
    assert main(["run", str(path), "--output", str(tmp_path / "out"), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "fluid volume 0.06 m^2 (the patches enclose 0.06)" in err, err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["fill"]["volume_requested"] == pytest.approx(exact)
    assert summary["fill"]["points_added"] == 10  # half of the 20-column layer at 0.15 m


@pytest.mark.parametrize("d", [2, 3])
def test_initial_disorder_moves_each_coordinate_by_at_most_its_amplitude(d):
    case, _ = tank(d, 0.14)
    still = np.asarray(gw.Simulation(case, name="fill").positions)
    case["fluid"]["initial_disorder"] = 0.2
    moved = np.asarray(gw.Simulation(case, name="fill").positions)
    again = np.asarray(gw.Simulation(case, name="fill").positions)
    shift = moved - still
    assert np.abs(shift).max() <= 0.2 * 0.02 + 1e-12
    assert np.abs(shift).max() > 0.15 * 0.02  # uniform in [-0.2, 0.2] spacings: some near the bound
    assert abs(shift.mean()) < 0.01 * 0.02  # no drift of the whole fill
    np.testing.assert_array_equal(moved, again)  # the same seed, the same start
    case["fluid"]["disorder_seed"] = 7
    assert not np.array_equal(np.asarray(gw.Simulation(case, name="fill").positions), moved)
