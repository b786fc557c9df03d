#!/usr/bin/env bash
# Installs greenwater and runs every test: the C++ tests (CTest), a C++ consumer of the
# installed library (find_package(greenwater)), and the Python tests (pytest).
# Usage: bash scripts/test.sh [extra pytest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/setup_system.sh
python3 -m pip install --quiet ".[test]"

# C++ library and tests. The CUDA kernels are compiled by the pip build above (when nvcc is
# present); this build tests the host library, so it skips them to save time.
cmake -S . -B build/cpp -G Ninja -DCMAKE_BUILD_TYPE=Release -DGREENWATER_BUILD_TESTS=ON \
  -DGREENWATER_ENABLE_CUDA=OFF -DCMAKE_INSTALL_PREFIX="$PWD/build/install" >/dev/null
cmake --build build/cpp -j "$jobs"
(cd build/cpp && ctest --output-on-failure -j "$jobs")

# Another C++ code using the installed library.
cmake --install build/cpp >/dev/null
cmake -S tests/cpp/consumer -B build/consumer -G Ninja -DCMAKE_PREFIX_PATH="$PWD/build/install" >/dev/null
cmake --build build/consumer >/dev/null
./build/consumer/greenwater_consumer

python3 -m pytest tests/python "$@"
