"""Which backends this build has, and the CPU thread count."""

from __future__ import annotations

from greenwater import _core


def backends() -> list[str]:
    """Backends usable now: ``["openmp"]``, plus ``"cuda"`` when built with CUDA and a GPU is present."""
    return list(_core.available_backends())


def build_info() -> dict:
    """Version, compiled backends, the CUDA device (or why there is none) and the OpenMP thread count."""
    return {
        "version": _core.__version__,
        "compiled_backends": list(_core.compiled_backends()),
        "available_backends": backends(),
        "cuda_device": _core.cuda_device(),
        "openmp_threads": _core.openmp_threads(),
    }


def num_threads() -> int:
    """Threads the OpenMP backend uses."""
    return int(_core.openmp_threads())


def set_num_threads(n: int) -> None:
    """Sets the OpenMP thread count (results do not depend on it: reductions are deterministic)."""
    if int(n) < 1:
        raise ValueError(f"set_num_threads: n must be at least 1 (got {n})")
    _core.set_openmp_threads(int(n))
