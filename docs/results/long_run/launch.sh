#!/usr/bin/env bash
# Issue 12's long run: PPO+PSL on (b) with the recipe study's winner (discount 0.995),
# aiming at the paper's 100M steps. It continues the recipe study's gamma0995 run (same
# config and seed; steps 0-3M are that run's), with a policy snapshot every 10M steps
# (b_psl/snapshots/) for the validation curve. Rerunning this script resumes it exactly.
# THREADS (default 2, both cores: the run alone) steps its 8 envs; the thread count
# changes nothing in the run, so a leg that shares the machine may take THREADS=1.
# SWITCH=dt200_rows (once, at the 5M checkpoint, after validating it under both presets)
# trains the rest of the run under that physics preset; config.json records the switch.
# Stop with `pkill -USR1 -f "cpgwalk train --resume b_psl( |$)"` (at its next checkpoint,
# nothing lost; -TERM stops at once, losing the updates since the last checkpoint).
set -euo pipefail
cd "$(dirname "$0")"
nohup cpgwalk train --resume b_psl --total-steps "${TOTAL_STEPS:-100000000}" \
  --threads "${THREADS:-2}" ${SWITCH:+--switch-physics "$SWITCH"} --quiet >> b_psl.log 2>&1 &
