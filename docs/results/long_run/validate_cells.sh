#!/usr/bin/env bash
# The validation seed's other cells for long-run snapshots, beside validate.sh's (a) and (b)
# at 0 N: (a)-(d) with 300 N pushes and (c), (d) at 0 N, 20 episodes each, 1000 s cap,
# seed 123, 10 % noise, physics dt200_rows, one thread.
#   ./validate_cells.sh NAME POLICY.pt [POLICY.pt ...]
#   e.g. ./validate_cells.sh kl b_psl_kl/snapshots/policy_{10076160,20070400}.pt
# writes validation_NAME_300N_dt200_rows.jsonl and validation_NAME_cd_dt200_rows.jsonl; a
# policy already in a file is read back, not re-run (so add snapshots to a file as they come).
set -euo pipefail
cd "$(dirname "$0")"
[ $# -ge 2 ] || { echo "validate_cells.sh: give NAME and at least one policy file (see the header)" >&2; exit 2; }
name="$1"; shift
common=(--episodes 20 --cap 1000 --seed 123 --num-envs 4 --threads "${THREADS:-1}" --physics dt200_rows --quiet)
cpgwalk evaluate --policy "$@" --scenarios a b c d --forces 300 "${common[@]}" \
  --results "validation_${name}_300N_dt200_rows.jsonl"
cpgwalk evaluate --policy "$@" --scenarios c d --forces 0 "${common[@]}" \
  --results "validation_${name}_cd_dt200_rows.jsonl"
