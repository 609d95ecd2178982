#!/usr/bin/env bash
# The main job: installs what it needs, then plays the shipped PPO+PSL policy on the
# uneven terrain (scenario b, 30 s), prints a summary and writes an HTML replay.
# Arguments go to `cpgwalk play`, e.g. --scenario d --push 300 --policy baseline.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
. .venv/bin/activate
mkdir -p runs
cpgwalk play --scenario b --seconds 30 --replay runs/replay.html "$@"
