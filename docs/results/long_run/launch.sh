#!/usr/bin/env bash
# Issue 12's long run: PPO+PSL on (b) with the recipe study's winner (discount 0.995),
# aiming at the paper's 100M steps. It continues the recipe study's gamma0995 run (same
# config and seed; steps 0-3M are that run's), with a policy snapshot every 10M steps
# (b_psl/snapshots/) for the validation curve. Rerunning this script resumes it exactly.
# From update 611 (5M steps) it trains under physics dt200_rows (config.json records the
# switch; it was made once, with --switch-physics, and is not repeated here).
# By default the rollouts run on two Ray workers of 4 envs each on one local machine
# (RAY=local WORKERS=2 THREADS=1: 1.06-1.12x the samples/s of one process stepping 8
# envs on 2 threads, measured here in alternating legs, README). The run is the same bit
# for bit either way, so a leg may take RAY=none WORKERS=1 THREADS=2 (no Ray), or
# THREADS=1 with RAY=none when it shares the machine. Ray starts its workers at nice 15
# (its worker_niceness setting), so beside any other process they yield almost entirely
# (86 samples/s beside two evaluations, against 2,900 alone); `--ray local` starts them
# at the driver's priority (RAY_worker_niceness=0 unless the environment sets it).
# Stop with `pkill -USR1 -f "cpgwalk train --resume b_psl( |$)"` (at its next checkpoint,
# nothing lost; -TERM stops at once, losing the updates since the last checkpoint).
set -euo pipefail
cd "$(dirname "$0")"
nohup cpgwalk train --resume b_psl --total-steps "${TOTAL_STEPS:-100000000}" \
  --ray "${RAY:-local}" --workers "${WORKERS:-2}" --threads "${THREADS:-1}" \
  --quiet >> b_psl.log 2>&1 &
