#!/usr/bin/env bash
# Validation of a track's snapshot, the cells of this folder's README: seed 123 (not Table
# I's 7), 20 episodes per cell, 1000 s cap, 10 % noise (evaluate's default), dt200_rows;
# 0 N on (a)-(d) and 300 N on (a) and (b), in two results files (resumable: run it again
# after an interruption).
#   ./validate.sh paper_b32k 40009728     the snapshot paper_b32k/snapshots/policy_40009728.pt
# Compare: cpgwalk compare --reference policy_30064640 \
#   validation_<run>_*.jsonl ../long_run/validation_g999_30M_dt200_rows.jsonl ...
set -euo pipefail
cd "$(dirname "$0")"
run="${1:?usage: validate.sh RUN STEPS}"; steps="${2:?usage: validate.sh RUN STEPS}"
policy="$run/snapshots/policy_${steps}.pt"
[ -f "$policy" ] || { echo "validate.sh: no snapshot $policy (ls $run/snapshots)" >&2; exit 2; }
CPGWALK="${CPGWALK:-cpgwalk}"
common=(--policy "$policy" --episodes 20 --cap-s 1000 --seed 123 --num-envs 4 --num-threads "${THREADS:-1}"
        --physics-preset dt200_rows --quiet)
"$CPGWALK" evaluate "${common[@]}" --scenario a b c d --push-force-n 0 --results "validation_${run}_${steps}_0N.jsonl"
"$CPGWALK" evaluate "${common[@]}" --scenario a b --push-force-n 300 --results "validation_${run}_${steps}_300N.jsonl"
