#!/usr/bin/env bash
# Issue 12's branches of the long run, both forked from its checkpoint of update 611
# (5,005,312 steps: the last one under `default`, the one that walks flat ground (a) in 20
# of 20 validation episodes), each changing one thing against the (b)-only run, which goes
# on as the paper's reference (launch.sh). Like the reference from update 611 on, both
# train under dt200_rows.
#   b_psl_kl:  the KL-adaptive learning rate (--lr-schedule kl, target 0.01), where the
#              reference's updates run at approx KL 0.08-0.10 with a constant 3e-4;
#   b_psl_mix: 2 of the 8 envs on flat ground (a) (--scenario b b b b b b a a).
# At 10M the KL branch walked flat ground in 20 of 20 validation episodes where the two
# others fell in 8 and 9 (README): b_psl_kl became the long run and is resumed by
# launch.sh (two Ray workers); this script stays the record of the fork, and resumes
# b_psl_mix (and b_psl_kl, on one thread) if ever wanted.
# The first call forks them (cpgwalk train --fork-from; the source checkpoint is taken from
# git, commit 35132c1, and its sha256 is recorded in each branch's config.json); later calls
# resume them. Each steps its envs on one thread (two runs, two cores). Stop them at their
# next checkpoint: pkill -USR1 -f "cpgwalk train --(resume|fork-from) .*b_psl_(kl|mix)( |$)"
set -euo pipefail
cd "$(dirname "$0")"
SOURCE_COMMIT=35132c1
src=""
if [ ! -f b_psl_kl/checkpoint.pt ] || [ ! -f b_psl_mix/checkpoint.pt ]; then
  src="$(mktemp -d)"
  git archive "$SOURCE_COMMIT" b_psl/checkpoint.pt b_psl/progress.csv | tar -x -C "$src"
fi
launch() {  # name, flags of the change
  local name="$1"; shift
  if [ -f "$name/checkpoint.pt" ]; then
    nohup cpgwalk train --resume "$name" --total-steps "${TOTAL_STEPS:-100000000}" --quiet >> "$name.log" 2>&1 &
  else
    nohup cpgwalk train --fork-from "$src/b_psl" --run-dir "$name" --total-steps "${TOTAL_STEPS:-100000000}" \
      --physics-preset dt200_rows --threads 1 --ray none --workers 1 "$@" --quiet >> "$name.log" 2>&1 &
  fi
}
launch b_psl_kl --lr-schedule kl
launch b_psl_mix --scenario b b b b b b a a
