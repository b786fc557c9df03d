#!/usr/bin/env bash
# Installs greenwater and runs every test: the C++ tests (CTest), a C++ consumer of the
# installed library (find_package(greenwater)), and the Python tests (pytest).
# Usage: bash scripts/test.sh [extra pytest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/setup_system.sh

# One build for everything: `pip install .` builds the library once (with the CUDA kernels when
# nvcc is present), the Python extension and, in the same CMake tree, the C++ tests. The tree is
# kept (build/test-<python>), so a second run only recompiles what changed; the wheel is the one a
# plain `pip install .` makes (the C++ tests are not installed into it).
build="build/test-$(python3 -c 'import sys; print(sys.implementation.cache_tag)')"
CMAKE_BUILD_PARALLEL_LEVEL="$jobs" python3 -m pip install --quiet \
  -C build-dir="$build" -C cmake.define.GREENWATER_BUILD_TESTS=ON ".[test]"

# C++ tests, on the library the Python package was built from.
ctest --test-dir "$build" --output-on-failure -j "$jobs"

# Another C++ code using the installed library: the same build's C++ headers, library and CMake
# package (a component of their own, left out of the wheel).
cmake --install "$build" --component greenwater_cpp --prefix "$PWD/build/install" >/dev/null
cmake -S tests/cpp/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH="$PWD/build/install" >/dev/null
cmake --build build/consumer >/dev/null
./build/consumer/greenwater_consumer

# Python tests, one worker per core with one thread each (pytest-xdist): on two cores the suite
# took 11 min this way against 15.5 min in one process with two threads (the longest wave test
# gains only 1.25x from a second thread). Each file stays on one worker (--dist loadfile): the
# wave tests share one run per module.
OMP_NUM_THREADS=1 python3 -m pytest tests/python -n "$jobs" --dist loadfile "$@"
