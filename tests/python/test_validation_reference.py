"""Reference-data readers and validation error measures / charts (greenwater.validation).

The readers are checked against facts stated in the reference files' comments (ranges,
peaks, lid and wall values); the error measures against synthetic signals with known
answers; every chart must write a non-empty PNG.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from greenwater.validation import compare, reference

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
REPO = Path(__file__).resolve().parents[2]  # the folder holding pyproject.toml


@pytest.fixture(autouse=True)
def _from_repo_root(monkeypatch):
    """Run from the repository root, so reference_dir() finds ../shared/reference however
    pytest was started (the package may be installed outside the repository)."""
    monkeypatch.chdir(REPO)
    try:
        reference.reference_dir()
    except FileNotFoundError as err:
        pytest.skip(f"reference data not available: {err}")


def _finite_sorted(*arrays):
    n = len(arrays[0])
    assert n > 0
    for a in arrays:
        assert isinstance(a, np.ndarray) and a.ndim == 1 and len(a) == n
        assert np.all(np.isfinite(a))
    assert np.all(np.diff(arrays[0]) >= 0), "abscissa not sorted"


# ----------------------------------------------------------------------------- locating the data


def test_reference_dir_prefers_the_environment_variable(tmp_path, monkeypatch):
    monkeypatch.setenv("GREENWATER_REFERENCE_DIR", str(tmp_path))
    assert reference.reference_dir() == tmp_path.resolve()


def test_reference_dir_falls_back_to_the_repository_and_says_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.delenv("GREENWATER_REFERENCE_DIR", raising=False)
    found = reference.reference_dir()
    assert found.is_dir() and (found / "README.md").is_file()
    assert found.name == "reference" and found.parent.name == "shared"
    # a missing env folder falls through to the repository's copy
    monkeypatch.setenv("GREENWATER_REFERENCE_DIR", str(tmp_path / "missing"))
    assert reference.reference_dir() == found
    # nothing found anywhere: the message names the places looked at
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(reference, "__file__", str(tmp_path / "pkg" / "reference.py"))
    with pytest.raises(FileNotFoundError, match="GREENWATER_REFERENCE_DIR") as err:
        reference.reference_dir()
    assert str(tmp_path / "missing") in str(err.value)


# ----------------------------------------------------------------------------- readers


def test_martin_moyce_surge_front():
    T, Z = reference.martin_moyce_surge_front()
    _finite_sorted(T, Z)
    assert 1.0 <= Z[0] < 1.2 and 0.3 < T[0] < 0.5  # starts near the initial width
    assert np.all(np.diff(Z) > 0)  # the front only advances
    assert 3.0 <= T[-1] < 3.5 and 3.5 < Z[-1] < 4.5
    Td, Zd = reference.martin_moyce_surge_front_digitised()
    _finite_sorted(Td, Zd)
    assert Td[-1] > 9.0
    # Table 2 and the Fig. 3 curve agree (file comment: Z = 3.00 at T = 2.51 vs 2.995 at 2.547)
    assert np.interp(2.51, Td, Zd) == pytest.approx(3.0, abs=0.1)


def test_martin_moyce_residual_height():
    tau, H = reference.martin_moyce_residual_height()
    _finite_sorted(tau, H)
    assert np.all(np.diff(H) < 0) and 0.9 < H[0] <= 1.0 and 0.0 < H[-1] < 0.2


def test_koshizuka_oka_surge_front_in_martin_moyce_variables():
    T, Z = reference.koshizuka_oka_surge_front()
    _finite_sorted(T, Z)
    assert T[0] == 0.0 and Z[0] == pytest.approx(1.0)
    assert np.all(np.diff(Z) > 0) and 3.0 < T[-1] < 3.2
    # same non-dimensional front as Martin & Moyce to within the experimental scatter
    Tm, Zm = reference.martin_moyce_surge_front()
    err = compare.surge_front_error(T, Z, Tm, Zm)
    assert err["n_points"] >= 10 and err["max_abs"] < 0.4


def test_lobovsky_single_event_in_seconds_and_pascals():
    t, p1 = reference.lobovsky_pressure(1)
    _finite_sorted(t, p1)
    # 20 kHz; the file prints T to 6 significant digits, so single steps jitter by a few %
    assert (t[-1] - t[0]) / (len(t) - 1) == pytest.approx(5.0e-5, rel=1e-4)
    assert np.all(np.abs(np.diff(t) / 5.0e-5 - 1) < 0.05)
    assert 0.0 < t[0] < 1e-4 and 1.2 < t[-1] < 1.3
    i = int(np.argmax(p1))
    assert 5e3 < p1[i] < 1.2e4  # file: peak P = 3.04, 8.96 kPa
    assert p1[i] == pytest.approx(3.04 * 2943.0, rel=0.01)
    assert t[i] == pytest.approx(2.455 * math.sqrt(0.3 / 9.81), abs=2e-3)
    t2, p2 = reference.lobovsky_pressure(2)
    assert np.array_equal(t, t2) and 1e3 < p2.max() < p1.max()
    T, P = reference.lobovsky_pressure(1, nondimensional=True)
    assert P.max() == pytest.approx(3.04, abs=0.01)
    with pytest.raises(ValueError, match="sensor"):
        reference.lobovsky_pressure(7)


def test_lobovsky_sensor2_band_and_sensor1_digitised():
    t, med, lo, hi = reference.lobovsky_sensor2_band()
    _finite_sorted(t, med, lo, hi)
    assert np.all(lo <= med) and np.all(med <= hi)
    assert 5e3 < med.max() < 6e3  # file: median 1.87 (5.5 kPa) at T = 2.60
    assert t[np.argmax(med)] == pytest.approx(2.60 * math.sqrt(0.3 / 9.81), abs=5e-3)
    td, pd = reference.lobovsky_sensor1_digitised()
    _finite_sorted(td, pd)
    assert pd.max() == pytest.approx(2.843 * 2943.0, rel=0.01)
    # the digitised curve follows the single-event record: same impact time
    te, pe = reference.lobovsky_pressure(1)
    assert td[np.argmax(pd)] == pytest.approx(te[np.argmax(pe)], abs=5e-3)


def test_lobovsky_geometry():
    g = reference.LOBOVSKY_H300
    assert (g["tank_length_m"], g["tank_height_m"], g["tank_width_m"]) == (1.61, 0.6, 0.15)
    assert (g["column_length_m"], g["column_height_m"]) == (0.6, 0.3)
    assert g["sensor1_height_m"] == 0.003
    assert g["tank_length_m"] - g["column_length_m"] == pytest.approx(g["gate_to_downstream_wall_m"])
    assert g["pressure_scale_Pa"] == pytest.approx(2943.0)


@pytest.mark.parametrize("re", [100, 400])
def test_ghia_profiles(re):
    y, u = reference.ghia_u_vertical(re)
    _finite_sorted(y, u)
    assert y[0] == 0.0 and y[-1] == 1.0 and len(y) == 17
    assert u[-1] == 1.0 and u[0] == 0.0  # lid and bottom wall
    assert -0.4 < u.min() < -0.1
    x, v = reference.ghia_v_horizontal(re)
    _finite_sorted(x, v)
    assert x[0] == 0.0 and x[-1] == 1.0 and v[0] == 0.0 and v[-1] == 0.0
    assert v.max() > 0.1 and v.min() < -0.2
    with pytest.raises(ValueError, match="Re"):
        reference.ghia_u_vertical(1000)


# ----------------------------------------------------------------------------- error measures


def test_surge_front_error_known_answers():
    Tr, Zr = reference.martin_moyce_surge_front()
    zero = compare.surge_front_error(Tr, Zr, Tr, Zr)  # identical series
    assert zero["rms"] == pytest.approx(0.0, abs=1e-12) and zero["max_abs"] == pytest.approx(0.0, abs=1e-12)
    assert zero["n_points"] == int(np.count_nonzero(Tr <= 3.0))
    T = np.linspace(0.0, 4.0, 81)
    # a shifted line: Z_sim = Z_ref + 0.25 exactly at every reference time
    line = lambda t: 1.0 + 0.9 * t  # noqa: E731
    Tref = np.array([0.5, 1.0, 1.5, 2.0, 2.5, 3.5])
    out = compare.surge_front_error(T, line(T) + 0.25, Tref, line(Tref))
    assert out["n_points"] == 5  # T = 3.5 beyond T_max
    assert out["rms"] == pytest.approx(0.25) and out["max_abs"] == pytest.approx(0.25)
    assert out["mean_relative"] == pytest.approx(np.mean(0.25 / line(Tref[:5])))
    # the simulation covers only T in [1, 2]: only those reference times count
    sub = (T >= 1.0) & (T <= 2.0)
    assert compare.surge_front_error(T[sub], line(T[sub]), Tref, line(Tref))["n_points"] == 3
    none = compare.surge_front_error([5.0, 6.0], [1.0, 2.0], Tref, line(Tref))
    assert none["n_points"] == 0 and math.isnan(none["rms"])


def test_pressure_peak_and_impulse_of_a_half_sine():
    A, T0, T = 5000.0, 0.4, 0.02
    t = np.linspace(0.0, 1.0, 200001)
    p = np.where((t >= T0) & (t <= T0 + T), A * np.sin(np.pi * (t - T0) / T), 0.0)
    out = compare.pressure_peak_and_impulse(t, p)
    assert out["peak"] == pytest.approx(A, rel=1e-6)
    assert out["t_peak"] == pytest.approx(T0 + T / 2, abs=1e-5)
    assert out["impulse"] == pytest.approx(2 * A * T / np.pi, rel=1e-5)
    rise = T / np.pi * (np.arcsin(0.9) - np.arcsin(0.1))
    assert out["rise_time"] == pytest.approx(rise, rel=1e-3)
    # a window: half the pulse (the rise) holds half the impulse
    half = compare.pressure_peak_and_impulse(t, p, t_window=(0.3, T0 + T / 2))
    assert half["impulse"] == pytest.approx(A * T / np.pi, rel=1e-5)
    # unsorted input is sorted first
    order = np.random.default_rng(0).permutation(t.size)
    assert compare.pressure_peak_and_impulse(t[order], p[order])["impulse"] == pytest.approx(out["impulse"])


def test_first_crossing_of_a_half_sine():
    A, T0, T = 5000.0, 0.4, 0.02
    t = np.linspace(0.0, 1.0, 200001)
    p = np.where((t >= T0) & (t <= T0 + T), A * np.sin(np.pi * (t - T0) / T), 0.0)
    # A sin(pi s / T) = A / 4 at s = T asin(1/4) / pi
    assert compare.first_crossing(t, p, 0.25 * A) == pytest.approx(T0 + T * np.arcsin(0.25) / np.pi, abs=1e-6)
    assert math.isnan(compare.first_crossing(t, p, 2 * A))
    assert math.isnan(compare.first_crossing(t, p, 0.25 * A, t_window=(0.0, 0.3)))


def test_oscillation_index_smooth_and_noisy():
    t = np.linspace(0.0, 1.0, 4001)
    hump = np.exp(-(((t - 0.5) / 0.08) ** 2))
    assert compare.oscillation_index(t, hump, (0.0, 1.0)) == pytest.approx(1.0, abs=1e-3)
    noisy = hump + 0.05 * np.sin(2 * np.pi * 200 * t)
    assert compare.oscillation_index(t, noisy, (0.0, 1.0)) > 1.5
    assert math.isnan(compare.oscillation_index(t, np.ones_like(t), (0.0, 1.0)))


def test_profile_error():
    y, u = reference.ghia_u_vertical(400)
    zero = compare.profile_error(y, u, y, u)  # identical series
    assert zero["rms"] == pytest.approx(0.0, abs=1e-12) and zero["n_points"] == len(y)
    off = compare.profile_error(y, u - 0.01, y, u)
    assert off["rms"] == pytest.approx(0.01) and off["max_abs"] == pytest.approx(0.01)
    # reference points outside the simulated range are left out, not extrapolated
    ys = np.linspace(0.0, 0.5, 201)
    assert compare.profile_error(ys, np.interp(ys, y, u), y, u)["n_points"] == int(np.count_nonzero(y <= 0.5))


# ----------------------------------------------------------------------------- charts


def _is_png(path: Path) -> bool:
    path = Path(path)
    return path.is_file() and path.stat().st_size > 1000 and path.read_bytes()[:8] == PNG_MAGIC


def test_charts_write_png(tmp_path):
    Tm, Zm = reference.martin_moyce_surge_front()
    T = np.linspace(0, 3.2, 50)
    out = compare.plot_surge_front([("sim", T, np.interp(T, Tm, Zm) * 1.02)], tmp_path / "front.png")
    assert _is_png(out)

    te, pe = reference.lobovsky_pressure(1)
    sim = [("sim", te[::50] - 0.01, pe[::50] * 0.9)]
    assert _is_png(compare.plot_lobovsky_pressure(sim, 1, tmp_path / "p1.png", time_shift=0.01))
    assert _is_png(compare.plot_lobovsky_pressure(sim, 2, tmp_path / "sub" / "p2.png"))

    y, u = reference.ghia_u_vertical()
    x, v = reference.ghia_v_horizontal()
    cavity = compare.plot_cavity_profiles([("sim", y, u * 0.95)], [("sim", x, v * 0.95)], tmp_path / "cavity.png")
    assert _is_png(cavity)

    pts = [("LDD", 1.0, 0.1), ("LDD", 4.0, 0.03), ("SPH", 2.0, 0.2), ("bad", 0.0, 0.1)]
    assert _is_png(compare.plot_error_vs_cost(pts, tmp_path / "cost.png", ylabel="rms error of Z [-]"))

    t = np.linspace(0, 1, 100)
    assert _is_png(compare.plot_time_series([("sim", t, np.sin(t))], tmp_path / "ts.png", "eta [m]",
                                            reference=("exp", t[::10], np.sin(t[::10]))))


def test_signal_noise_sees_amplitude_not_smooth_trends():
    t = np.linspace(0.0, 1.0, 2001)
    hump = np.sin(np.pi * t) * 1000.0
    assert compare.signal_noise(t, hump, (0.1, 0.9), smoothing=0.01, sample=1e-3) < 1.0
    # a step-to-step flip of amplitude 50 on the hump: rms about 50
    flip = hump + 50.0 * (-1.0) ** np.arange(t.size)
    assert compare.signal_noise(t, flip, (0.1, 0.9), smoothing=0.01, sample=5e-4) == pytest.approx(50.0, rel=0.05)
    assert math.isnan(compare.signal_noise(t, hump, (0.1, 0.11), smoothing=0.01, sample=1e-3))
