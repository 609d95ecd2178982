#!/usr/bin/env bash
# Issue 12's validation protocol for a long-run snapshot: flat ground (a) and (b) at 0 N,
# 20 episodes each, the paper's 1000 s cap, validation seed 123 (never Table I's seed 7),
# physics dt200_rows, one thread (so that it can run beside a training run).
#   ./validate.sh RUN STEPS [NAME]   e.g. ./validate.sh b_psl_kl 10002432 kl_10M
# evaluates RUN/snapshots/policy_STEPS.pt into validation_NAME_dt200_rows.jsonl
# (NAME defaults to RUN_STEPS). The evaluation resumes from that file if it was cut short.
# The other cells (300 N on (a)-(d), (c) and (d) at 0 N): validate_cells.sh.
set -euo pipefail
cd "$(dirname "$0")"
run="$1"; steps="$2"; name="${3:-${run}_${steps}}"
policy="$run/snapshots/policy_${steps}.pt"
[ -f "$policy" ] || { echo "validate.sh: no snapshot $policy (ls $run/snapshots)" >&2; exit 2; }
exec cpgwalk evaluate --policy "$policy" --scenarios a b --forces 0 --episodes 20 --cap 1000 \
  --seed 123 --num-envs 4 --threads "${THREADS:-1}" --physics dt200_rows \
  --results "validation_${name}_dt200_rows.jsonl"
