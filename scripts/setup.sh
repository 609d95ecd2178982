#!/usr/bin/env bash
# Idempotent set-up on a fresh Debian machine: system packages, a virtual environment in
# .venv, torch (CPU wheel) and this package. Safe to run again; skips what is there.
#   ./scripts/setup.sh          what the main job needs (scripts/demo.sh)
#   ./scripts/setup.sh --test   that plus the test tools: GoogleTest, Chromium (the replay
#                               test), pytest and stable-baselines3 (scripts/test.sh), and
#                               icub-models (the iCub robot's URDF, for its tests)
#   --editable                  (with either) install the package editable: edits to
#                               python/trainer are live without reinstalling; a C++ change
#                               needs this script (or `pip install -e .`) again
set -euo pipefail
cd "$(dirname "$0")/.."

WITH_TESTS=0
EDITABLE=()
for arg in "$@"; do
  case "$arg" in
    --test) WITH_TESTS=1 ;;
    --editable) EDITABLE=(-e) ;;
    *) echo "setup.sh: unknown argument '$arg' (--test, --editable)" >&2; exit 2 ;;
  esac
done

APT_PACKAGES=(cmake ninja-build g++ pkg-config libbullet-dev libeigen3-dev libtinyxml2-dev
              libtomlplusplus-dev pybind11-dev python3-venv)
[ "$WITH_TESTS" = 1 ] && APT_PACKAGES+=(libgtest-dev chromium)
missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi

PYTHON=${PYTHON:-python3}
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
. .venv/bin/activate
python -m pip install -q --upgrade pip
python -c "import torch" 2>/dev/null || python -m pip install -q torch==2.13.0
if [ "$WITH_TESTS" = 1 ]; then
  # icub: the tests load and stand iCub from the icub-models package, and fail without it.
  python -m pip install -q ${EDITABLE[@]+"${EDITABLE[@]}"} ".[test,icub]"
else
  python -m pip install -q ${EDITABLE[@]+"${EDITABLE[@]}"} .
fi
