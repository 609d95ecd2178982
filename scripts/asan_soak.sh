#!/usr/bin/env bash
# The soak (`cpgwalk bench --soak`) with the C++ extension built under AddressSanitizer and
# UBSan: the Python side of the sanitizer run in scripts/test.sh, which covers the C++
# tests only. This is how the seesaw race of (d) was found (a heap corruption that plain
# runs showed once in CI). Not part of the test suite: the sanitized build of the module
# alone takes about 6 minutes on 2 cores.
#
#   ./scripts/asan_soak.sh [SEEDS...]     default seeds: 0 1 2 3 4 5 6 7 8 9
#
# Environment: CPGWALK_ASAN_SOAK_STEPS (env steps per seed, default 4000). Exits 1 at the
# first seed whose run fails or prints a sanitizer report; the report is on stderr.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
. .venv/bin/activate

build=build/asan-python
pkg="$build/pkg"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCPGWALK_SANITIZE=ON \
      -DCPGWALK_BUILD_PYTHON=ON -DCPGWALK_BUILD_TESTS=OFF \
      -DPython_EXECUTABLE="$(command -v python)"
cmake --build "$build" --target _core

# The package from the source tree, with the sanitized module and the assets beside it.
rm -rf "$pkg" && mkdir -p "$pkg"
cp -r python/trainer "$pkg/cpgwalk"
cp -r assets "$pkg/cpgwalk/assets"
cp "$build"/cpp/bindings/_core*.so "$pkg/cpgwalk/"

# Python itself is not sanitized: the runtimes are preloaded.
preload="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libubsan.so)"
steps="${CPGWALK_ASAN_SOAK_STEPS:-4000}"
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(0 1 2 3 4 5 6 7 8 9)
for seed in "${seeds[@]}"; do
  log="$build/soak-seed$seed.err"
  if ! LD_PRELOAD="$preload" PYTHONPATH="$pkg" \
       ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
       python -m cpgwalk bench --soak --soak-steps "$steps" --soak-envs 2 --soak-seed "$seed" \
       > /dev/null 2> "$log" || grep -q "runtime error\|ERROR: AddressSanitizer" "$log"; then
    grep -v "env steps/s" "$log" >&2 || true
    echo "asan soak: seed $seed FAILED (log: $log)" >&2
    exit 1
  fi
  echo "asan soak: seed $seed clean ($steps env steps)"
done
