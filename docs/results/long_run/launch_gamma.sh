#!/usr/bin/env bash
# Issue 12's branch b_psl_kl_g999: the long run b_psl_kl forked at its checkpoint of update
# 2750 (22,528,000 steps: the checkpoint in git nearest its 20M snapshot, the shipped
# policy; 1M steps after its training reward stopped rising) with one change, the discount 0.995 -> 0.999 (a 20 s
# value horizon at 50 Hz instead of 4 s). Why: from 20M to 40M the long run's validation
# reward rate rose in every cell while its durations fell ((a) 0 falls -> 13 of 20 at
# 40M; (d) start-up falls), the signature of a policy trading survival for speed under a
# horizon too short to see the fall's cost (README, "The long run").
# The first call forks it (cpgwalk train --fork-from; the source checkpoint comes from git,
# commit 8fdad39, its sha256 recorded in the branch's config.json); later calls resume it.
# By default one env thread, no Ray (it shares the machine with the long run, also on one
# thread then: RAY=none WORKERS=1 THREADS=1 ./launch.sh); alone, RAY=local WORKERS=2 gives
# it both cores (the run is the same bit for bit either way). A policy snapshot every 2.5M steps.
# Stop it at its next checkpoint: pkill -USR1 -f "cpgwalk train --(resume|fork-from) .*b_psl_kl_g999( |$)"
set -euo pipefail
cd "$(dirname "$0")"
name=b_psl_kl_g999
SOURCE_COMMIT=8fdad39
if [ -f "$name/checkpoint.pt" ]; then
  nohup cpgwalk train --resume "$name" --total-steps "${TOTAL_STEPS:-100000000}" --threads "${THREADS:-1}" \
    --ray "${RAY:-none}" --workers "${WORKERS:-1}" --quiet >> "$name.log" 2>&1 &
else
  src="$(mktemp -d)"
  git archive "$SOURCE_COMMIT" b_psl_kl/checkpoint.pt b_psl_kl/progress.csv b_psl_kl/config.json | tar -x -C "$src"
  nohup cpgwalk train --fork-from "$src/b_psl_kl" --run-dir "$name" --total-steps "${TOTAL_STEPS:-100000000}" \
    --gamma 0.999 --snapshot-every-steps 2500000 --threads 1 --ray none --workers 1 --quiet >> "$name.log" 2>&1 &
fi
