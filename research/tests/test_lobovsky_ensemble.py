"""The ensemble script behind the impact-noise figures (docs/decisions/003-wall-clearance-and-wall-constraint.md, docs/decisions/014-impact-noise-remedies-not-kept.md):
runs differ only by their initial velocity noise, and the solver settings of a variant reach
the solver (a variant that differs gives a different run)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import lobovsky_ensemble as le  # noqa: E402


def test_runs_and_variants_differ_and_repeat():
    a = le.run_once(0.02, {}, 0)
    b = le.run_once(0.02, {}, 0)
    c = le.run_once(0.02, {}, 1)
    d = le.run_once(0.02, {"settings": {"wall_clearance": 0.4}}, 0)
    assert a["impulse"] == b["impulse"] and a["noise"] == b["noise"]  # deterministic
    assert c["impulse"] != a["impulse"] and d["impulse"] != a["impulse"]
    assert a["impulse"] > 0 and a["noise"] >= 0
