#!/usr/bin/env bash
# The whole test suite: installs what it needs (the main job's set-up plus the test tools),
# then the C++ tests (ctest) and pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh --test
. .venv/bin/activate
# CPGWALK_WITH_SIM=ON: a machine without Bullet/tinyxml2 fails the configure instead of
# silently running only the engine tests.
cmake -S . -B build/ctest -G Ninja -DCMAKE_BUILD_TYPE=Release -DCPGWALK_BUILD_PYTHON=OFF \
      -DCPGWALK_WITH_SIM=ON ${CPGWALK_CMAKE_ARGS:-}
cmake --build build/ctest
ctest --test-dir build/ctest --output-on-failure -j2
python -m pytest -q tests/python

# The C++ tests again under AddressSanitizer and UBSan (any report fails the run). The
# long walking grid and the binary's end-to-end walks are left out: they add minutes
# under the sanitizers and exercise no code the other tests do not. Set
# CPGWALK_SKIP_SANITIZE=1 to skip this part locally.
if [ "${CPGWALK_SKIP_SANITIZE:-0}" != "1" ]; then
  cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCPGWALK_BUILD_PYTHON=OFF \
        -DCPGWALK_WITH_SIM=ON -DCPGWALK_SANITIZE=ON
  cmake --build build/asan
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure -j2 -E 'CommandGrid|^gait\.walk|^gait\.schedule_walk|PhysicsProofs'
fi
