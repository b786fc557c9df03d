"""The initial fill (initial_fill.py): whole lattice layers, within half a layer of the volume the
patches enclose for a free surface at any height, that volume exactly where the surface lies on a
lattice face, and still water that stays still either way (a partial layer of points matched to
the volume set it moving at 0.6 m/s: docs/decisions/022-whole-layers-at-the-free-surface.md)."""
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
def test_the_fill_is_within_half_a_layer_of_the_enclosed_volume(d, level):
    # the lattice holds whole layers: 0.15 m at 0.02 m gives 0.14 m (7 of 7.5 layers)
    case, exact = tank(d, level)
    sim = gw.Simulation(case, name="fill")
    cell = 0.02 ** d
    layer = exact / level * 0.02  # the surface's area times the spacing
    assert sim.fill["volume_requested"] == pytest.approx(exact, rel=1e-9)
    assert abs(sim.fill["volume_filled"] - exact) <= 0.5 * layer + 1e-12
    assert sim.fill["volume_filled"] == pytest.approx(sim.initial_points * cell)
    assert sim.fill["volume_filled"] == pytest.approx(sim.fluid_volume(), rel=1e-9)
    top = np.asarray(sim.positions)[:, -1].max()
    assert abs(top + 0.5 * 0.02 - level) <= 0.5 * 0.02 + 1e-9  # the top layer's cells end within half a layer


def test_still_water_between_lattice_faces_stays_still():
    # water 0.155 m deep at 0.02 m: the fill keeps 8 whole layers (0.16 m of cells). Matched to the
    # volume by whole points (match_volume(whole_points=True)), a 2 m tank 0.305 / 0.295 m deep
    # started moving at 0.62 / 0.41 m/s within 0.5 s (0.002 with whole layers)
    case, _ = tank(2, 0.155)
    case["end_time"] = 1.0
    sim = gw.Simulation(case, name="still")
    sim.run(progress=False)
    assert float(np.max(sim.log["max_speed"])) < 0.02


@pytest.mark.parametrize("d", [2, 3])
def test_a_surface_on_a_lattice_face_keeps_the_lattice(d):
    case, exact = tank(d, 0.14)
    sim = gw.Simulation(case, name="fill")
    assert sim.fill["volume_filled"] == pytest.approx(exact, rel=1e-9)
    assert sim.initial_points == round(exact / 0.02 ** d)


def test_the_fill_is_reported(tmp_path, capsys):
    from greenwater.cli import main
    case, exact = tank(2, 0.15)
    path = tmp_path / "case.json"
    path.write_text(json.dumps(case))
    assert main(["run", str(path), "--output", str(tmp_path / "out"), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "fluid volume 0.056 m^2 (the patches enclose 0.06)" in err, err  # 7 whole layers for 7.5
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["fill"]["volume_requested"] == pytest.approx(exact)
    assert summary["fill"]["volume_filled"] == pytest.approx(0.4 * 0.14)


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
