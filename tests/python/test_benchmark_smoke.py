"""``greenwater bench operators`` on a small cloud: the report is complete, and the scipy
search it compares with finds the same neighbour lists as ours. No timing is checked."""

from __future__ import annotations

import json

import numpy as np
import pytest

from greenwater import _core
from greenwater.benchmarks import operators as bench


def neighbour_sets(lists) -> list[set[int]]:
    """Each point's neighbours as a set, self excluded, from CSR (offsets, indices) or from Python lists."""
    if isinstance(lists, tuple):
        offsets, indices = lists
        rows = [indices[offsets[i]:offsets[i + 1]] for i in range(len(offsets) - 1)]
    else:
        rows = list(lists)
    return [set(map(int, row)) - {i} for i, row in enumerate(rows)]


@pytest.mark.parametrize("method", sorted(bench.SCIPY_METHODS))
@pytest.mark.parametrize("dim", [2, 3])
def test_scipy_search_finds_our_neighbour_lists(dim, method):
    points, delta = bench.lattice_cloud(3000 if dim == 2 else 2000, dim, seed=4)
    radius = bench.DEFAULT_H_OVER_SPACING[dim] * delta
    ours = _core.find_neighbours2d(points, radius) if dim == 2 else _core.find_neighbours3d(points, radius)
    theirs = bench.scipy_neighbours(points, radius, method, workers=2)
    expected = neighbour_sets(ours)
    assert neighbour_sets(theirs) == expected
    assert min(map(len, expected)) > 0
    assert bench.scipy_entries(theirs, method) == ours[1].size


def test_lattice_cloud_is_a_permuted_scattered_lattice():
    points, delta = bench.lattice_cloud(1000, 3, seed=1)
    assert points.shape == (1000, 3) and delta == 0.1
    nodes = np.round(points / delta)
    assert np.abs(points - nodes * delta).max() <= bench.SCATTER * delta / 2
    ids = nodes.astype(int) @ [100, 10, 1]
    assert sorted(ids) == list(range(1000))  # one point per lattice node
    assert not np.all(np.diff(ids) > 0)  # in shuffled order


def non_positive_numbers(tree, path="") -> list[tuple[str, float]]:
    """Every (path, number) in a JSON tree that is not a positive finite number."""
    bad = []
    if isinstance(tree, dict):
        for k, v in tree.items():
            bad += non_positive_numbers(v, f"{path}.{k}")
    elif isinstance(tree, list):
        for k, v in enumerate(tree):
            bad += non_positive_numbers(v, f"{path}[{k}]")
    elif isinstance(tree, (int, float)) and not isinstance(tree, bool):
        if not (np.isfinite(tree) and tree > 0):
            bad.append((path, tree))
    return bad


def test_benchmark_writes_every_figure(tmp_path, capsys):
    out = tmp_path / "b.json"
    # 5000 points (71^2, 17^3): every figure of the report is there at any size, and a few
    # milliseconds per operation stay well above the timer's resolution
    assert bench.main(["--sizes", "5000", "--repeats", "1", "--json", str(out)]) == 0
    report = json.loads(out.read_text())
    assert {"machine", "settings", "stream_triad", "traffic_model", "results"} <= report.keys()
    assert {"cpu", "logical_cpus", "numpy", "scipy", "greenwater"} <= report["machine"].keys()
    assert report["settings"]["threads"] >= 1
    assert report["stream_triad"]["bytes_per_s"] > 0
    assert [(r["dim"], r["dtype"]) for r in report["results"]] == [(2, "float64"), (3, "float64")]
    for rec in report["results"]:
        assert rec["neighbours_per_point"] > 10
        assert set(rec["orders"]) == set(bench.ORDERS)
        for order in rec["orders"].values():
            search = order["neighbour_search"]
            assert search["scipy_over_greenwater"] > 0
            assert set(order["operators"]) == set(bench.OPERATIONS)
            for fig in [search["greenwater"], search["scipy"], *order["operators"].values()]:
                assert {"median_s", "points_per_s", "ns_per_point", "bytes", "bandwidth_bytes_per_s",
                        "stream_fraction"} <= fig.keys()
                assert not non_positive_numbers(fig)
    printed = capsys.readouterr().out
    assert "STREAM triad" in printed and "greenwater speed-up vs scipy" in printed


def test_solver_benchmark_report(tmp_path):
    from greenwater.benchmarks import solver

    out = tmp_path / "bench.json"
    assert solver.main(["--sizes", "800", "--steps", "3", "--repeats", "1", "--no-3d", "--output", str(out)]) == 0
    rows = json.loads(out.read_text())["rows"]
    # the fixed tank, then the same dam break in a swaying tank (its bodies phase timed)
    assert [r["moving_tank"] for r in rows] == [False, True]
    assert rows[0]["points"] > 0 and rows[0]["point_steps_per_second"] > 0 and rows[1]["speedup"] > 0
    assert abs(sum(rows[0]["phase_share"].values()) - 1) < 1e-9
    assert rows[0]["phase_share"]["bodies"] == 0 and rows[1]["phase_share"]["bodies"] > 0


def test_solver_benchmark_compares_preconditioners(tmp_path, capsys):
    from greenwater.benchmarks import solver

    out = tmp_path / "bench.json"
    assert solver.main(["--sizes", "3000", "--steps", "2", "--repeats", "1", "--no-3d", "--output", str(out),
                        "--preconditioners", "jacobi", "amg", "--no-moving-tank"]) == 0
    rows = json.loads(out.read_text())["rows"]
    assert [r["preconditioner"] for r in rows] == ["jacobi", "amg"]
    assert rows[0]["speedup"] == 1.0 and rows[1]["speedup"] > 0
    # a V-cycle per application: several times fewer Krylov iterations than the diagonal
    assert rows[1]["iterations"] * 4 < rows[0]["iterations"]
    assert "(x" in capsys.readouterr().out


def test_solver_benchmark_compares_sound_speeds(tmp_path):
    from greenwater.benchmarks import solver

    out = tmp_path / "bench.json"
    assert solver.main(["--sizes", "800", "--steps", "3", "--repeats", "1", "--no-3d", "--output", str(out),
                        "--sound-speeds", "0", "auto", "--no-moving-tank"]) == 0
    rows = json.loads(out.read_text())["rows"]
    assert [r["sound_speed"] for r in rows] == [0.0, "auto"]
    assert rows[0]["speedup"] == 1.0 and rows[1]["speedup"] > 0
