"""greenwater.waves as a user would call it: each theory alone, on (N, 2) and (N, 3) points, against
the dispersion relation, its own surface conditions and the spectrum it was drawn from."""

import math

import numpy as np
import pytest

import greenwater as gw

G = 9.80665


def test_airy_wavelength_follows_the_dispersion_relation():
    w = gw.waves.Airy(height=0.2196, period=1.56, depth=1.5)
    k = 2 * math.pi / w.wavelength
    assert G * k * math.tanh(k * 1.5) == pytest.approx((2 * math.pi / 1.56) ** 2, rel=1e-12)
    assert w.wavelength == pytest.approx(3.75, abs=0.01)  # thesis table 5.5 #9
    deep = gw.waves.Airy(height=0.1, period=2.0, depth=500.0)
    assert deep.phase_speed == pytest.approx(G * 2.0 / (2 * math.pi), rel=1e-9)  # c = g T / 2 pi
    assert gw.waves.wavenumber(2 * math.pi / 1.56, 1.5) == pytest.approx(k, rel=1e-12)


def test_2d_points_are_the_vertical_plane_of_3d_ones():
    w = gw.waves.Airy(height=0.1, period=1.4, depth=1.0)
    x = np.linspace(0.0, w.wavelength, 7)
    z = np.linspace(-0.9, 0.0, 7)
    p2 = np.column_stack([x, z])
    p3 = np.column_stack([x, np.full(7, 0.3), z])
    assert w.elevation(p2, 0.4).shape == (7,)
    assert w.velocity(p2, 0.4).shape == (7, 2)
    assert w.velocity(p3, 0.4).shape == (7, 3)
    np.testing.assert_allclose(w.velocity(p2, 0.4), w.velocity(p3, 0.4)[:, [0, 2]], atol=1e-14)
    np.testing.assert_allclose(w.elevation(p2, 0.4), w.elevation(p3, 0.4), atol=1e-14)
    assert w.velocity([0.0, -0.5], 0.0).shape == (2,)  # one point
    # the crest is at x = 0 at t = 0, moving towards +x
    assert w.elevation([0.0, 0.0], 0.0) == pytest.approx(0.05)
    assert w.velocity([0.0, 0.0], 0.0)[0] > 0


def test_surface_conditions():
    w = gw.waves.Airy(height=0.1, period=1.4, depth=1.0)  # Wheeler-stretched by default
    x = np.linspace(0.0, w.wavelength, 11)
    eta = w.elevation(np.column_stack([x, np.zeros(11)]), 0.3)
    surface = np.column_stack([x, eta])
    # zero pressure on the actual surface: p + rho g z = rho g eta there
    np.testing.assert_allclose(w.dynamic_pressure(surface, 0.3, density=1025.0), 1025.0 * G * eta, atol=1e-9)
    # no flow through the floor
    np.testing.assert_allclose(w.velocity(np.column_stack([x, np.full(11, -1.0)]), 0.3)[:, 1], 0.0, atol=1e-12)
    # local acceleration = d u / dt at a point below the troughs
    p = np.array([[0.3, -0.4]])
    fd = (w.velocity(p, 0.3 + 1e-6) - w.velocity(p, 0.3 - 1e-6)) / 2e-6
    np.testing.assert_allclose(w.acceleration(p, 0.3), fd, atol=1e-6)


def test_stokes2_has_sharper_crests_and_the_same_height():
    s = gw.waves.Stokes2(height=0.15, period=1.6, depth=1.5)
    a = gw.waves.Airy(height=0.15, period=1.6, depth=1.5)
    crest, trough = s.elevation([[0.0, 0.0], [s.wavelength / 2, 0.0]], 0.0)
    assert crest - trough == pytest.approx(0.15, abs=1e-12)
    assert crest > 0.075 > -trough
    assert s.wavelength == pytest.approx(a.wavelength)
    assert 0 < s.ursell < 26
    assert s.steepness == pytest.approx(0.15 / s.wavelength)


def test_fenton_satisfies_the_free_surface_conditions_of_a_steep_wave():
    # the thesis's wave (table 5.5 #9) and one near breaking (H / lambda = 0.12 in 1 m of water)
    for height, period in ((0.2196, 1.6), (0.45, 1.6)):
        w = gw.waves.Fenton(height=height, period=period, depth=1.0, order=20 if height > 0.3 else 10)
        x = np.linspace(0.0, w.wavelength, 41)
        crest, trough = w.elevation([[0.0, 0.0], [w.wavelength / 2, 0.0]], 0.0)
        assert crest - trough == pytest.approx(height, rel=1e-6)
        eta = w.elevation(np.column_stack([x, 0 * x]), 0.3)
        xx = np.linspace(0.0, w.wavelength, 4001)[:-1]
        assert abs(w.elevation(np.column_stack([xx, 0 * xx]), 0.3).mean()) < 1e-9 * height  # mean level = still level
        surface = np.column_stack([x, eta])
        # dynamic condition: p = 0 on the surface, so p + rho g z = rho g eta there
        np.testing.assert_allclose(w.dynamic_pressure(surface, 0.3, density=1000.0), 1000.0 * 9.80665 * eta,
                                   atol=1e-4 * 1000 * 9.80665 * height)  # exact at the collocation points
        # kinematic condition of a steady wave: (u - c) eta_x = w on the surface
        h = 1e-6
        slope = (w.elevation(np.column_stack([x + h, 0 * x]), 0.3) - w.elevation(np.column_stack([x - h, 0 * x]), 0.3)) / (2 * h)
        u = w.velocity(surface, 0.3)
        np.testing.assert_allclose((u[:, 0] - w.phase_speed) * slope, u[:, 1], atol=1e-4 * w.phase_speed)
        # local acceleration = du/dt below the troughs
        p = np.array([[0.3, -0.5]])
        fd = (w.velocity(p, 0.3 + 1e-6) - w.velocity(p, 0.3 - 1e-6)) / 2e-6
        np.testing.assert_allclose(w.acceleration(p, 0.3), fd, atol=1e-6)
    # steep waves are longer and faster than Airy's; a gentle one is Airy's
    a = gw.waves.Airy(height=0.2196, period=1.6, depth=1.0)
    f = gw.waves.Fenton(height=0.2196, period=1.6, depth=1.0)
    assert 1.02 < f.phase_speed / a.phase_speed < 1.05
    gentle = gw.waves.Fenton(height=0.002, period=1.6, depth=1.0)
    assert gentle.wavelength == pytest.approx(a.wavelength, rel=1e-4)
    # its mass transport is Stokes's drift, E / (rho c) = g a^2 / (2 c)
    assert gentle.mass_flux == pytest.approx(9.80665 * 0.001 ** 2 / (2 * a.phase_speed), rel=1e-2)
    assert f.phase_speed_zero_mass_flux == pytest.approx(f.phase_speed - f.mass_flux / 1.0)
    p = np.array([[0.4, -0.3], [1.3, -0.8]])
    np.testing.assert_allclose(gentle.velocity(p, 0.2), gw.waves.Airy(height=0.002, period=1.6, depth=1.0,
                                                                       stretching="none").velocity(p, 0.2), rtol=2e-3)


def test_fenton_refuses_a_wave_beyond_breaking():
    with pytest.raises(ValueError, match="Fenton: no steady wave of height 0.9 m"):
        gw.waves.Fenton(height=0.9, period=1.6, depth=1.0)
    with pytest.raises(ValueError, match="Fenton: order"):
        gw.waves.Fenton(height=0.1, period=1.6, depth=1.0, order=1)


def test_a_fenton_wave_from_the_case_file():
    from greenwater.case import CaseError, validate_case

    c = validate_case(_tank_case(waves={"theory": "fenton", "height": 0.05, "period": 1.2, "depth": 0.5,
                                        "still_water_level": 0.5}))
    w = gw.waves.from_case(c["waves"])
    assert isinstance(w, gw.waves.Fenton) and w.order == 10 and w.height == 0.05
    with pytest.raises(CaseError, match=r"waves\.order: only used by theory \"fenton\""):
        validate_case(_tank_case(waves={"theory": "airy", "height": 0.05, "period": 1.2, "depth": 0.5,
                                        "still_water_level": 0.5, "order": 8}))
    with pytest.raises(CaseError, match=r"waves\.stretching: not used"):
        validate_case(_tank_case(waves={"theory": "fenton", "height": 0.05, "period": 1.2, "depth": 0.5,
                                        "still_water_level": 0.5, "stretching": "wheeler"}))


def test_a_lattice_field_converges_on_the_field_it_samples():
    # a function sampled onto a lattice and interpolated linearly: second order in the node spacing
    a = gw.waves.Airy(height=0.1, period=1.6, depth=1.0)
    rng = np.random.default_rng(1)
    p = np.column_stack([rng.uniform(0.2, 3.8, 200), rng.uniform(-0.9, -0.1, 200)])
    errors = []
    for n in (40, 80):
        lat = gw.waves.Lattice.from_functions(np.linspace(0, 3.2, 4 * n // 5 + 1), np.linspace(0, 4, n + 1),
                                              np.linspace(-1, 0.1, n // 4 + 1), a.elevation, a.velocity,
                                              dynamic_pressure=a.dynamic_pressure)
        errors.append([np.abs(lat.velocity(p, 1.234) - a.velocity(p, 1.234)).max(),
                       np.abs(lat.elevation(p, 1.234) - a.elevation(p, 1.234)).max(),
                       np.abs(lat.dynamic_pressure(p, 1.234) - a.dynamic_pressure(p, 1.234)).max()])
    ratio = np.array(errors[0]) / np.array(errors[1])
    assert np.all(ratio > 3.3), ratio
    # outside the lattice: the nearest node's values
    lat = gw.waves.Lattice([0.0, 1.0], [0.0, 1.0], [-1.0, 0.0], np.array([[0.0, 0.1], [0.2, 0.3]]),
                           np.ones((2, 2, 2, 2)))
    assert lat.elevation([[5.0, 0.0]], 7.0)[0] == pytest.approx(0.3)
    assert lat.elevation([[0.5, 0.0]], 0.5)[0] == pytest.approx(0.15)
    np.testing.assert_allclose(lat.velocity([[0.5, 3.0]], 0.5), [[1.0, 1.0]])
    assert lat.dynamic_pressure([[0.5, -0.5]], 0.5)[0] == 0.0


def test_a_lattice_field_in_3d_and_its_errors():
    a = gw.waves.Airy(height=0.05, period=1.2, depth=0.8, direction=0.4)
    x, y, z, t = np.linspace(0, 2, 41), np.linspace(0, 1, 21), np.linspace(-0.8, 0.05, 18), np.linspace(0, 1.2, 25)
    lat = gw.waves.Lattice.from_functions(t, x, z, a.elevation, a.velocity, y=y)
    p = np.array([[0.73, 0.41, -0.3], [1.52, 0.88, -0.6]])
    # (omega dt)^2 / 8 = 0.9 % from the 24 time steps per period: within 2 % of the amplitude
    np.testing.assert_allclose(lat.velocity(p, 0.37), a.velocity(p, 0.37), atol=0.02 * 0.025 * 2 * math.pi / 1.2)
    np.testing.assert_allclose(lat.elevation(p, 0.37), a.elevation(p, 0.37), atol=0.02 * 0.025)
    with pytest.raises(ValueError, match=r"Lattice: velocity must have shape \(2, 2, 2, 2\)"):
        gw.waves.Lattice([0, 1], [0, 1], [-1, 0], np.zeros((2, 2)), np.zeros((2, 2, 2, 3)))
    with pytest.raises(ValueError, match="the time nodes must be finite and increasing"):
        gw.waves.Lattice([1, 0], [0, 1], [-1, 0], np.zeros((2, 2)), np.zeros((2, 2, 2, 2)))
    with pytest.raises(ValueError, match="Lattice: elevation must have shape"):
        gw.waves.Lattice([0, 1], [0, 1], [-1, 0], np.zeros((2, 3)), np.zeros((2, 2, 2, 2)))


def test_a_lattice_field_drives_a_relaxation_zone():
    # a zone whose target is a current given on a lattice moves the fluid as the same current
    # given as a theory does
    t, x, z = [0.0, 10.0], [-1.0, 5.0], [-1.0, 1.0]
    u = np.zeros((2, 2, 2, 2))
    u[..., 0] = 0.2
    runs = []
    for target in (gw.waves.Lattice(t, x, z, np.zeros((2, 2)), u), gw.waves.Current([0.2, 0.0])):
        sim = gw.Simulation(_tank_case(), name="lattice")
        sim.add_relaxation_zone("left", [-1, -1], [1.5, 2], "-x", target=target, still_water_level=0.5)
        sim.run(until=0.2, progress=False)
        runs.append(sim.velocities)
    assert np.abs(runs[0]).max() > 0.05
    np.testing.assert_allclose(runs[0], runs[1], atol=1e-6)  # the blend of equal nodes rounds in the last bit


def test_irregular_sea_from_a_spectrum():
    sea = gw.waves.Irregular(hs=0.1, tp=1.8, depth=1.5, spectrum="jonswap", gamma=3.3, components=150, seed=7)
    assert 4 * math.sqrt(sea.m0) == pytest.approx(0.1, rel=0.01)
    w = sea.components["omega"]
    t = np.linspace(0.0, 2 * math.pi / (w[1] - w[0]), 40001)[:-1]  # one repeat period of the record
    eta = np.array([sea.elevation([0.5, 0.0], ti) for ti in t[::20]])
    assert np.var(eta) == pytest.approx(sea.m0, rel=0.05)
    again = gw.waves.Irregular(hs=0.1, tp=1.8, depth=1.5, components=150, seed=7)
    np.testing.assert_array_equal(again.components["phase"], sea.components["phase"])
    other = gw.waves.Irregular(hs=0.1, tp=1.8, depth=1.5, components=150, seed=8)
    assert not np.array_equal(other.components["phase"], sea.components["phase"])
    # the density integrates to hs^2 / 16, PM as well
    om = np.linspace(1e-3, 40.0, 200001)
    for spectrum in ("jonswap", "pierson_moskowitz"):
        s = gw.waves.spectral_density(om, hs=0.1, tp=1.8, spectrum=spectrum)
        assert np.trapezoid(s, om) == pytest.approx(0.1 ** 2 / 16, rel=1e-3)


def test_one_component_is_an_airy_wave_and_current_adds_nothing_else():
    d = 1.5
    one = gw.waves.Irregular.from_components(amplitude=[0.05], omega=[2 * math.pi / 1.6], phase=[0.3], depth=d)
    airy = gw.waves.Airy(height=0.1, period=1.6, depth=d, phase=0.3)
    p = np.array([[0.2, -0.3], [1.1, 0.02]])
    np.testing.assert_allclose(one.velocity(p, 0.7), airy.velocity(p, 0.7), atol=1e-13)
    np.testing.assert_allclose(one.elevation(p, 0.7), airy.elevation(p, 0.7), atol=1e-14)
    c = gw.waves.Current([0.4, 0.0])
    np.testing.assert_allclose(c.velocity(p, 3.0), [[0.4, 0.0], [0.4, 0.0]])
    np.testing.assert_allclose(c.elevation(p, 3.0), 0.0)


@pytest.mark.parametrize("make, field", [
    (lambda: gw.waves.Airy(height=-0.1, period=1.0, depth=1.0), "Airy: height"),
    (lambda: gw.waves.Airy(height=0.1, period=0.0, depth=1.0), "Airy: period"),
    (lambda: gw.waves.Stokes2(height=0.1, period=1.0, depth="deep"), "Stokes2: depth"),
    (lambda: gw.waves.Airy(height=0.1, period=1.0, depth=1.0, stretching="linear"), "Airy: stretching"),
    (lambda: gw.waves.Irregular(hs=0.1, tp=1.0, depth=1.0, spectrum="bretschneider"), "Irregular: spectrum"),
    (lambda: gw.waves.Irregular(hs=0.1, tp=1.0, depth=1.0, components=0), "Irregular: components"),
    (lambda: gw.waves.Current([1.0]), "Current: velocity"),
    (lambda: gw.waves.Airy(height=0.1, period=1.0, depth=1.0).velocity(np.zeros((3, 4)), 0.0), "points"),
])
def test_bad_input_names_the_field(make, field):
    with pytest.raises(ValueError, match=field):
        make()


def _records(kr: float, positions, depth=1.0, period=1.6, height=0.2, t_end=32.0):
    w = 2 * math.pi / period
    k = gw.waves.wavenumber(w, depth)
    t = np.arange(0.0, t_end, 0.01)
    return t, [0.5 * height * np.cos(k * x - w * t) + kr * 0.5 * height * np.cos(k * x + w * t + 0.7)
               for x in positions]


def test_reflection_analysis_recovers_the_coefficient():
    from greenwater.wave_analysis import reflection, wave_height

    positions = [6.0, 6.4, 7.1]  # lambda = 3.7 m: x12 ~ lambda / 9, x13 ~ lambda / 3.4
    for kr in (0.0, 0.05, 0.3):
        t, eta = _records(kr, positions)
        out = reflection(t, eta, positions, depth=1.0, start=0.0, end=32.0)
        assert out["reflection_coefficient"] == pytest.approx(kr, abs=2e-3)
        assert out["incident_height"] == pytest.approx(0.2, rel=0.02)
        assert out["peak_period"] == pytest.approx(1.6, rel=0.01)
    # the record's height: a single wave of 0.2 m
    t, eta = _records(0.0, [0.0])
    assert wave_height(t, eta[0]) == pytest.approx(0.2, rel=1e-3)
    assert wave_height(t, eta[0], start=3.2, end=16.0, period=1.6) == pytest.approx(0.2, rel=1e-3)
    with pytest.raises(ValueError, match="three probe records"):
        reflection(t, eta[:1], [0.0], depth=1.0)


def test_reflection_command_line(tmp_path, capsys):
    from greenwater.cli import main

    positions = [6.0, 6.4, 7.1]
    t, eta = _records(0.1, positions)
    f = tmp_path / "probes.csv"
    f.write_text("time,w0,w1,w2\n" + "\n".join(f"{a},{b},{c},{d}" for a, b, c, d in zip(t, *eta)))
    assert main(["waves", "reflection", str(f), "--probes", "w0", "w1", "w2", "--positions", "6.0", "6.4", "7.1",
                 "--depth", "1.0"]) == 0
    out = capsys.readouterr().out
    assert "reflection coefficient 0.10" in out
    assert main(["waves", "reflection", str(f), "--probes", "w0", "w1", "w9", "--positions", "6.0", "6.4", "7.1",
                 "--depth", "1.0"]) == 2
    assert "no column 'w9'" in capsys.readouterr().err


def test_wavemaker_strokes_follow_biesel():
    # shallow water: H / S -> kd for a piston, kd / 2 for a flap; deep water: 2 and 2 (kd - 1) / kd
    d, T = 0.1, 20.0
    kd = gw.waves.wavenumber(2 * math.pi / T, d) * d
    assert 0.1 / gw.waves.piston_stroke(0.1, T, d) == pytest.approx(kd, rel=0.01)
    assert 0.1 / gw.waves.flap_stroke(0.1, T, d) == pytest.approx(kd / 2, rel=0.01)
    assert 0.1 / gw.waves.piston_stroke(0.1, 1.0, 50.0) == pytest.approx(2.0, rel=1e-6)
    kd = gw.waves.wavenumber(2 * math.pi, 50.0) * 50.0
    assert 0.1 / gw.waves.flap_stroke(0.1, 1.0, 50.0) == pytest.approx(2 * (kd - 1) / kd, rel=1e-6)
    m = gw.waves.wavemaker_motion("piston", 0.2196, 1.6, 1.0, end=10.0)
    s = gw.waves.piston_stroke(0.2196, 1.6, 1.0)
    late = m["time"] > 2 * 1.6
    assert np.abs(m["displacement"][late, 0]).max() == pytest.approx(s / 2, rel=1e-3)
    assert m["displacement"][0, 0] == 0.0 and np.abs(m["displacement"][:5, 0]).max() < 1e-3 * s  # ramped in


# ---- the case file's waves, relaxation zones and wavemakers ----------------------------------------------
def _tank_case(**changes):
    raw = {
        "dimensions": 2,
        "fluid": {"density": 1000, "viscosity": 1e-6, "flood_points": [[1.0, 0.2]]},
        "resolution": {"spacing": 0.05},
        "patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [4, 1]},
                    "water": {"type": "free_surface", "geometry": "polyline", "points": [[-1, 0.5], [5, 0.5]]}},
    }
    raw.update(changes)
    return raw


def test_waves_and_zones_validate_with_their_defaults():
    from greenwater.case import validate_case

    c = validate_case(_tank_case(
        waves={"theory": "airy", "height": 0.05, "period": 1.2, "depth": 0.5, "still_water_level": 0.5},
        relaxation_zones={"gen": {"min": [0, -0.1], "max": [1, 1], "outer": "-x", "target": "waves"},
                          "end": {"min": [3, -0.1], "max": [4, 1], "outer": "+x", "target": "still", "rate": 8.0}}))
    assert c["waves"]["origin"] == [0.0] and c["waves"]["direction"] == 0.0
    assert c["relaxation_zones"]["gen"]["weighting"] == "exponential" and c["relaxation_zones"]["gen"]["beta"] == 3.5
    assert c["relaxation_zones"]["end"]["rate"] == 8.0
    w = gw.waves.from_case(c["waves"])
    assert isinstance(w, gw.waves.Airy) and w.height == 0.05


@pytest.mark.parametrize("changes, expected", [
    ({"waves": {"theory": "airy", "height": 0.05, "depth": 0.5, "still_water_level": 0.5}}, "waves.period: required"),
    ({"waves": {"theory": "cnoidal", "still_water_level": 0.5}}, "waves.theory"),
    ({"waves": {"theory": "current", "velocity": [0.1, 0.0]}}, "waves.still_water_level: required"),
    ({"relaxation_zones": {"z": {"min": [0, 0], "max": [1, 1], "outer": "+x", "target": "waves"}}},
     "relaxation_zones.z.target"),
    ({"relaxation_zones": {"z": {"min": [0, 0], "max": [1, 1], "outer": "+z", "target": "still"}}},
     "relaxation_zones.z.outer"),
    ({"relaxation_zones": {"z": {"min": [1, 0], "max": [0, 1], "outer": "+x", "target": "still"}}},
     "relaxation_zones.z.max"),
    ({"relaxation_zones": {"z": {"min": [0, 0], "max": [1, 1], "outer": "+x", "target": "still", "rate": -1}}},
     "relaxation_zones.z.rate"),
    ({"relaxation_zones": {"z": {"min": [0, 0], "max": [1, 1], "target": "still"}}}, "relaxation_zones.z.outer"),
    ({"relaxation_zones": {"z": {"min": [0, 0], "max": [1, 1], "outer": "+x", "width": 0.5, "target": "still"}}},
     "relaxation_zones.z.width"),
    ({"relaxation_zones": {"z": {"patch": "tank", "target": "still"}}}, "relaxation_zones.z.width: required"),
    ({"relaxation_zones": {"z": {"patch": "tank", "width": 0.5, "outer": "+x", "target": "still"}}},
     "relaxation_zones.z.outer"),
    ({"relaxation_zones": {"z": {"patch": "wall", "width": 0.5, "target": "still"}}}, "relaxation_zones.z.patch"),
    ({"relaxation_zones": {"z": {"patch": "water", "width": 0.5, "target": "still"}}}, "relaxation_zones.z.patch"),
    ({"relaxation_zones": {"z": {"patch": "tank", "width": 0.5, "min": [0, 0], "target": "still"}}},
     "relaxation_zones.z.max"),
    ({"patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [4, 1]},
                  "flap": {"type": "solid", "geometry": "polyline", "points": [[0.1, 0], [0.1, 1]],
                           "wavemaker": {"type": "flap", "height": 0.05, "period": 1.2, "depth": 0.5}}}},
     "patches.flap.wavemaker.hinge"),
    ({"patches": {"tank": {"type": "solid", "geometry": "box", "min": [0, 0], "max": [4, 1]},
                  "piston": {"type": "solid", "geometry": "polyline", "points": [[0.1, 0], [0.1, 1]],
                             "wavemaker": {"type": "paddle", "height": 0.05, "period": 1.2, "depth": 0.5}}}},
     "patches.piston.wavemaker.type"),
])
def test_wave_fields_name_their_errors(changes, expected):
    from greenwater.case import CaseError, validate_case

    with pytest.raises(CaseError, match=expected.replace(".", r"\.")):
        validate_case(_tank_case(**changes))


@pytest.fixture(scope="module")
def piston_tank(tmp_path_factory):
    """The shipped piston tank (cases/wave_tank_2d/case.json) at 40 mm over its 24 s (15 periods),
    run once for the tests below: (validation record, results folder)."""
    from greenwater.validation import cases

    out = tmp_path_factory.mktemp("wave_tank")
    rec = cases.wave_tank(out, spacing=0.04, until=24.0, file="case.json")
    return rec, out / "wave_tank_piston_40mm"


def test_numerical_wave_tank_makes_the_target_wave(piston_tank):
    """The shipped wave tank at 40 mm: over the last period before 8 s the piston's wave near it
    has the height its stroke was made for, no point is lost and the volume holds (the full run:
    greenwater validate wave_tank)."""
    import json
    from pathlib import Path

    from greenwater.output import read_probes
    from greenwater.wave_analysis import harmonic_height

    rec, results = piston_tank
    root = Path(__file__).resolve().parents[2] / "cases" / "wave_tank_2d"
    c = json.loads((root / "case.json").read_text())
    wm = c["patches"]["piston"]["wavemaker"]
    p = read_probes(results / "probes.csv")
    t = np.asarray(p["time"])
    xs = [w[0] for w in c["wave_probes"]]
    # the ramped train (full stroke from 3.2 s) passes x = 4 m by ~6 s (c_g = 1.44 m/s). At 40 mm
    # (5.5 spacings per wave height) one probe's height moves by up to 0.1 H between builds that
    # differ only in the order of floating-point sums, so the mean over 2-4 m carries the check
    # and each probe only a loose bound
    heights = {x: harmonic_height(t, np.asarray(p[f"w{i}"]), wm["period"], 8.0 - wm["period"], 8.0)
               for i, x in enumerate(xs) if 2.0 <= x <= 4.0}
    assert len(heights) >= 4
    assert np.mean(list(heights.values())) == pytest.approx(wm["height"], rel=0.12), heights
    for x, h in heights.items():
        assert h == pytest.approx(wm["height"], rel=0.3), x
    summary = json.loads((results / "summary.json").read_text())
    assert summary["points_removed"] == 0
    assert rec["volume_drift_max"] < 0.01


def test_the_wave_tanks_surface_keeps_its_density(piston_tank):
    """The piston tank at 40 mm over its 15 periods: the level and height the probes read (the top
    point) agree with those of the water's mass in a strip at each probe, so the surface layer has
    not loosened. Measured with the defaults: probes +1.8 cm, mass -0.6 cm, heights -12.3 / -13.8 %;
    without the density correction +10.9 / -3.9 cm and -2.8 / -17.9 %
    (docs/decisions/031-density-correction-with-waves.md)."""
    rec, _ = piston_tank
    assert rec["stopped"] is None
    assert rec["probe_level_mean_m"] - rec["mass_level_mean_m"] < 0.06, rec
    assert abs(rec["mass_level_mean_m"]) < 0.02, rec
    assert abs(rec["height_deviation_mean"] - rec["mass_height_deviation_mean"]) < 0.06, rec
    assert rec["mass_height_deviation_mean"] > -0.2, rec
    assert rec["volume_drift_max"] < 0.01
