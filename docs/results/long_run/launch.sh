#!/usr/bin/env bash
# Issue 12's long run, aiming at the paper's 100M steps: b_psl_kl, PPO+PSL on (b) with the
# recipe study's winner (discount 0.995). Steps 0-5M are the run b_psl (lr 3e-4 constant,
# physics default); from update 611 it is the branch forked from there with the KL-adaptive
# learning rate under physics dt200_rows (launch_branches.sh made the fork; config.json
# records it, forked_from). A policy snapshot every 10M steps (b_psl_kl/snapshots/) feeds
# the validation curve (validate.sh). Rerunning this script resumes it exactly.
#   RUN=b_psl ./launch.sh   resumes instead the constant-lr run (stopped at 11.9M: its 10M
#                           policy falls on flat ground, README).
# By default the rollouts run on two Ray workers of 4 envs each on one local machine
# (RAY=local WORKERS=2 THREADS=1: 1.06-1.12x the samples/s of one process stepping 8
# envs on 2 threads, measured here in alternating legs, README). The run is the same bit
# for bit either way, so a leg may take RAY=none WORKERS=1 THREADS=2 (no Ray), or
# THREADS=1 with RAY=none when it shares the machine. `--ray local` starts Ray's workers
# at the driver's priority (RAY_worker_niceness=0 unless the environment sets it; at
# Ray's own nice 15 they all but stop beside any other process).
# Stop with `pkill -USR1 -f "cpgwalk train --resume b_psl_kl( |$)"` (at its next
# checkpoint, nothing lost; -TERM stops at once, losing the updates since the last one).
set -euo pipefail
cd "$(dirname "$0")"
run="${RUN:-b_psl_kl}"
nohup cpgwalk train --resume "$run" --total-steps "${TOTAL_STEPS:-100000000}" \
  --ray "${RAY:-local}" --workers "${WORKERS:-2}" --threads "${THREADS:-1}" \
  --quiet >> "$run.log" 2>&1 &
