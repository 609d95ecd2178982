#!/usr/bin/env bash
# The whole test suite: installs what it needs, then the C++ tests (ctest) and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
. .venv/bin/activate
cmake -S . -B build/ctest -G Ninja -DCMAKE_BUILD_TYPE=Release -DCPGWALK_BUILD_PYTHON=OFF \
      ${CPGWALK_CMAKE_ARGS:-}
cmake --build build/ctest
ctest --test-dir build/ctest --output-on-failure -j2
python -m pytest -q tests/python
