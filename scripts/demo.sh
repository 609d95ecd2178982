#!/usr/bin/env bash
# The main job: installs what it needs, then simulates COMAN in a scenario and prints a
# summary (arguments go to `cpgwalk demo`, e.g. --scenario b --seconds 30).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
. .venv/bin/activate
cpgwalk demo "$@"
