"""CPU/GPU parity (tests/gpu/check_cuda_parity.py); runs only where a CUDA device is usable."""

import importlib.util
import pathlib

import pytest

import greenwater as gw

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "gpu" / "check_cuda_parity.py"


@pytest.mark.skipif("cuda" not in gw.backends(), reason="no usable CUDA device on this machine")
def test_cuda_matches_openmp():
    spec = importlib.util.spec_from_file_location("check_cuda_parity", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--require-gpu", "--points", "20000"]) == 0


def test_parity_script_reports_missing_gpu_cleanly():
    spec = importlib.util.spec_from_file_location("check_cuda_parity", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    if "cuda" not in gw.backends():
        assert module.main([]) == 0
        assert module.main(["--require-gpu"]) == 2
