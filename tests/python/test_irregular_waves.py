"""Irregular waves in a tank (cases/irregular_waves_2d, `greenwater validate irregular_waves`): the
spectrum tools on records with known moments, the return current of an irregular sea, and the coarse
run of the case."""
from __future__ import annotations

import math

import numpy as np

from greenwater import waves
from greenwater.validation import cases
from greenwater.wave_analysis import significant_height, spectrum


def test_spectrum_integrates_to_the_records_variance():
    # three sines of amplitudes a_k: variance sum a_k^2 / 2, so H_m0 = 4 sqrt(sum a_k^2 / 2)
    t = np.arange(0.0, 400.0, 0.02)
    a, f = np.array([0.03, 0.05, 0.02]), np.array([0.4, 0.62, 1.1])
    eta = 0.7 + (a[:, None] * np.cos(2 * np.pi * f[:, None] * t + np.array([[0.1], [1.3], [2.0]]))).sum(axis=0)
    ff, S = spectrum(t, eta, 0.0, t[-1], segment=50.0)
    assert abs(significant_height(ff, S) / (4 * math.sqrt(np.sum(a * a) / 2)) - 1) < 0.01
    # a band around the middle sine keeps its variance alone
    assert abs(significant_height(ff, S, (0.55, 0.7)) / (4 * 0.05 / math.sqrt(2)) - 1) < 0.03
    assert abs(ff[np.argmax(S)] - 0.62) < 0.02


def test_an_irregular_sea_returns_its_mass_transport():
    sea = waves.Irregular(hs=0.12, tp=1.6, depth=1.0, components=50)
    back = waves.with_return_current(sea)
    m = waves.mean_mass_flux(sea, 256 * 1.6, 1.0, samples=4096, levels=100)
    assert m > 0
    assert abs(back.parts[1].velocity_vector[0] + m / 1.0) < 1e-12


def test_irregular_waves_coarse(tmp_path):
    # greenwater validate irregular_waves --quick: 50 mm (Hs / Delta = 2.4), 16 peak periods. Measured:
    # H_m0 past the generating zone 11.4 % under the far field's own realisation over the same window
    # (the coarse spacing's damping), the peak +4.3 %, the volume within 0.21 % (200 Tp at 40 mm is
    # in the case README)
    rec = cases.irregular_waves(tmp_path, spacing=0.05, periods=16.0, segment_periods=8.0)
    assert rec["stopped"] is None
    assert len(rec["probes"]) == 4
    assert -0.3 < rec["hs_error_far_field"] < 0.05
    assert abs(rec["peak_frequency_error"]) < 0.2
    assert rec["volume_drift_max"] < 0.01
    assert (tmp_path / "irregular_waves.png").stat().st_size > 0
