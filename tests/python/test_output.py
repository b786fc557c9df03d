"""The results folder (snapshots, PVD index, probe and log tables, summary) and the progress bar."""

import io
import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from greenwater.output import ResultWriter, read_log, read_probes
from greenwater.progress import ProgressBar


@pytest.mark.parametrize("dim", [2, 3])
def test_snapshots_read_back_and_are_indexed(tmp_path, dim):
    rng = np.random.default_rng(dim)
    n = 50
    written = []
    with ResultWriter(tmp_path / "results", "dam", dim) as out:
        for k, t in enumerate([0.0, 0.05, 0.1]):
            x = rng.random((n, dim))
            u = rng.random((n, dim))
            data = {"velocity": u, "pressure": rng.random(n), "kind": np.arange(n, dtype=np.int32) % 3,
                    "free_surface": np.arange(n) % 2 == 0}
            path = out.snapshot(t, x, data)
            assert path == str(tmp_path / "results" / f"dam_{k:05d}.vtu")
            written.append((x, data))

    for k, (x, data) in enumerate(written):
        m = meshio.read(tmp_path / "results" / f"dam_{k:05d}.vtu")
        assert m.points.shape == (n, 3)
        np.testing.assert_array_equal(m.points[:, :dim], x)
        assert np.all(m.points[:, dim:] == 0)
        assert m.cells[0].type == "vertex" and m.cells[0].data.shape == (n, 1)
        assert m.point_data["velocity"].shape == (n, 3)
        np.testing.assert_array_equal(m.point_data["velocity"][:, :dim], data["velocity"])
        np.testing.assert_array_equal(m.point_data["pressure"], data["pressure"])
        np.testing.assert_array_equal(m.point_data["kind"], data["kind"])
        np.testing.assert_array_equal(m.point_data["free_surface"], data["free_surface"])

    root = ET.parse(tmp_path / "results" / "dam.pvd").getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    sets = root.findall("./Collection/DataSet")
    assert [s.get("file") for s in sets] == ["dam_00000.vtu", "dam_00001.vtu", "dam_00002.vtu"]
    assert [float(s.get("timestep")) for s in sets] == [0.0, 0.05, 0.1]
    assert not [p.name for p in (tmp_path / "results").iterdir() if p.name.endswith(".tmp")]


def test_snapshot_rejects_wrong_shapes(tmp_path):
    out = ResultWriter(tmp_path, "c", 2)
    with pytest.raises(ValueError, match=r"points: expected shape \(N, 2\)"):
        out.snapshot(0.0, np.zeros((4, 3)), {})
    with pytest.raises(ValueError, match=r"pressure: expected shape \(4,\) or \(4, 2\)"):
        out.snapshot(0.0, np.zeros((4, 2)), {"pressure": np.zeros(5)})


def test_an_empty_cloud_still_gives_a_snapshot(tmp_path):
    out = ResultWriter(tmp_path, "c", 3)
    path = out.snapshot(0.0, np.zeros((0, 3)), {"pressure": np.zeros(0)})
    assert ET.parse(path).getroot().find("./UnstructuredGrid/Piece").get("NumberOfPoints") == "0"
    assert len(ET.parse(tmp_path / "c.pvd").getroot().findall("./Collection/DataSet")) == 1


def test_probe_and_log_tables_round_trip(tmp_path):
    rng = np.random.default_rng(1)
    times = np.cumsum(rng.random(5)) / 7
    pressures = rng.normal(size=(5, 2)) * 1e4
    elevations = rng.random((5, 1))
    with ResultWriter(tmp_path, "c", 2, ["p0", "p1"], ["w0"]) as out:
        for t, p, w in zip(times, pressures, elevations):
            out.probes(t, p, w)
        out.log({"step": 1, "time": 0.1, "dt": 1e-3, "iterations": 12, "solver": "qmrcgstab"})
        out.log({"step": 2, "time": 1 / 3, "iterations": 14, "solver": "bicgstab"})
        with pytest.raises(ValueError, match="not in the header"):
            out.log({"step": 3, "residual": 1e-7})
        with pytest.raises(ValueError, match="expected 2 pressures and 1 elevations"):
            out.probes(1.0, [1.0], [0.0])

    assert (tmp_path / "probes.csv").read_text().splitlines()[0] == "time,p0,p1,w0"
    probes = read_probes(tmp_path / "probes.csv")
    assert list(probes) == ["time", "p0", "p1", "w0"]
    np.testing.assert_array_equal(probes["time"], times)  # exact: full precision
    np.testing.assert_array_equal(np.stack([probes["p0"], probes["p1"]], axis=1), pressures)
    np.testing.assert_array_equal(probes["w0"], elevations[:, 0])

    log = read_log(tmp_path / "log.csv")
    assert list(log) == ["step", "time", "dt", "iterations", "solver"]
    np.testing.assert_array_equal(log["step"], [1, 2])
    np.testing.assert_array_equal(log["time"], [0.1, 1 / 3])
    assert log["dt"][0] == 1e-3 and np.isnan(log["dt"][1])  # the missing cell
    assert list(log["solver"]) == ["qmrcgstab", "bicgstab"]


def test_an_unclosed_writer_leaves_complete_rows(tmp_path):
    out = ResultWriter(tmp_path, "c", 3, ["p0"], [])
    for k in range(3):
        out.probes(0.1 * k, [float(k)], [])
        out.log({"step": k, "time": 0.1 * k})
    # no close(): a run stopped here
    probes = read_probes(tmp_path / "probes.csv")
    np.testing.assert_array_equal(probes["p0"], [0.0, 1.0, 2.0])
    assert (tmp_path / "log.csv").read_text().endswith("\n")
    np.testing.assert_array_equal(read_log(tmp_path / "log.csv")["step"], [0, 1, 2])
    out.close()


def test_summary_converts_numpy_types(tmp_path):
    with ResultWriter(tmp_path, "c", 2) as out:
        out.summary({"steps": np.int64(212), "end_time": np.float32(1.5), "ok": np.bool_(True),
                     "probe_max": np.array([1.0, 2.5]), "nested": {"it": [np.int32(3)]}})
        assert json.loads((tmp_path / "summary.json").read_text()) == {
            "steps": 212, "end_time": 1.5, "ok": True, "probe_max": [1.0, 2.5], "nested": {"it": [3]}}
        out.summary({"steps": 213})  # replaced, not appended
    assert json.loads((tmp_path / "summary.json").read_text()) == {"steps": 213}


def test_progress_bar_in_a_log_stays_short():
    stream = io.StringIO()
    bar = ProgressBar(1.0, stream=stream)
    for step in range(1, 1001):
        bar.update(step / 1000, step, extra=f"it={step % 30}")
    bar.close()
    lines = stream.getvalue().splitlines()
    assert 10 <= len(lines) <= 12 and "\r" not in stream.getvalue()
    assert "100%" in lines[-1] and "t=1.000/1.000 s" in lines[-1] and "1000 steps" in lines[-1]
    assert lines[-1].startswith("[" + "#" * ProgressBar.width + "]") and lines[-1].endswith("it=10")


def test_progress_bar_redraws_in_place_on_a_terminal():
    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    bar = ProgressBar(2.0, stream=stream, min_interval=0.0)
    for step in range(1, 5):
        bar.update(0.5 * step, step)
    bar.close()
    text = stream.getvalue()
    assert text.count("\r") == 4 and text.endswith("\n") and text.count("\n") == 1
    assert "100%" in text.split("\r")[-1] and " 50%" in text.split("\r")[2]


def test_a_disabled_progress_bar_is_silent():
    stream = io.StringIO()
    bar = ProgressBar(1.0, stream=stream, enabled=False)
    bar.update(0.5, 10)
    bar.close()
    assert stream.getvalue() == ""
