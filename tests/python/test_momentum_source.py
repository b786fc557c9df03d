"""Choi & Yoon's internal wavemaker (thesis appendix I, `momentum_sources` in a case): the case
fields, appendix I's amplitude and the wave it makes (cases/wave_tank_2d/case_source.json)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from greenwater import waves
from greenwater.case import CaseError, validate_case
from greenwater.validation import cases

CASE = json.loads((Path(__file__).resolve().parents[2] / "cases" / "wave_tank_2d" / "case_source.json").read_text())


def test_a_momentum_source_needs_waves_it_can_make():
    raw = json.loads(json.dumps(CASE))
    raw.pop("waves")
    raw.pop("relaxation_zones")
    raw["momentum_sources"]["source"]["width"] = 0
    with pytest.raises(CaseError) as info:
        validate_case(raw)
    text = "\n".join(info.value.errors)
    assert "momentum_sources.source: a momentum source makes the waves of the waves section" in text
    assert "momentum_sources.source.width" in text
    raw = json.loads(json.dumps(CASE))
    raw["waves"] = {"theory": "current", "velocity": [0.1, 0.0], "still_water_level": 1.0}
    with pytest.raises(CaseError, match=r"makes airy, stokes2 or irregular waves"):
        validate_case(raw)


def test_the_source_amplitude_follows_appendix_i():
    H, T, d, w = 0.2196, 1.6, 1.0, 1.0
    om = 2 * math.pi / T
    k = waves.wavenumber(om, d)
    beta = 20 / w ** 2
    I = math.sqrt(math.pi / beta) * math.exp(-k * k / (4 * beta))
    lam, lam1 = -0.38955, -0.38955 + 1 / 3
    D = H * (om * om - lam1 * 9.80665 * k ** 4 * d ** 3) / (om * I * k * (1 - lam * (k * d) ** 2))
    assert abs(waves.momentum_source_amplitude(H, om, d, w) / D - 1) < 1e-12
    # linear in the height; an irregular sea's components each get their own
    assert abs(waves.momentum_source_amplitude(2 * H, om, d, w) / D - 2) < 1e-12
    sea = waves.Irregular(hs=0.1, tp=1.6, depth=1.0, components=20)
    comp = waves.momentum_source_components(sea, w)
    assert len(comp["amplitude"]) == 20 and all(a > 0 for a in comp["amplitude"])
    with pytest.raises(ValueError, match="makes Airy, Stokes2 or Irregular"):
        waves.momentum_source_components(waves.Current([0.1, 0.0]), w)


def test_the_source_makes_the_target_wave(tmp_path):
    # case_source.json at 40 mm (H / Delta = 5.5) to 12 s: near the source the first harmonic is the
    # target's within 15 % (measured over 24 s: +3.4 / -1.8 / -11.5 % at 1.5 / 2 / 2.5 m); the
    # volume stays (the source adds momentum, no mass: 0.2 %)
    rec = cases.wave_tank(tmp_path, spacing=0.04, until=12.0, file="case_source.json")
    near = [rec["heights_m"][x] for x in ("1.5", "2", "2.5")]
    assert all(abs(h / rec["target_height_m"] - 1) < 0.15 for h in near), near
    assert rec["volume_drift_max"] < 0.01
    assert rec["stopped"] is None
    assert (tmp_path / "wave_tank_source.png").stat().st_size > 0
