#!/usr/bin/env bash
# The two training tracks of Table I's robustness study (README of this folder), both
# forked from the run that produced the shipped policy: b_psl_kl_g999's checkpoint of update
# 3650 (29,900,800 steps; git d87dba3), the checkpoint in git nearest the shipped snapshot
# (30,064,640) that carries the whole training state.
#   ./launch.sh paper    the paper's protocol ((b) only, no pushes, no noise) with the
#                        paper's smallest batch: 8 envs x 4,096 = 32,768 samples per update
#                        (the 2,048-sample minibatch kept: 16 minibatches), to 100M steps.
#   ./launch.sh robust   beyond the paper: trained on what Table I tests (the `robust` case below),
#                        to at least 60M steps beyond the fork (100M in all by default).
#   ./launch.sh robust_sa  a branch of the robust track: its checkpoint of 59,064,320 steps
#                        (update 4540, git 416df81) trained on from there with the engine's step
#                        adjustment on (gain 0.5, deadband 0.03 m: ../step_adjustment/), the rest
#                        of its recipe kept; folder robust_sa_b32k_cpp (the C++ rollout already).
# The first call forks (cpgwalk train --fork-from, the source checkpoint taken from git,
# its sha256 recorded in config.json) into TRACK's folder; once that leg has a checkpoint,
# the next call forks it into TRACK_cpp (the C++ rollout); later calls resume TRACK_cpp exactly.
# Environment: CPGWALK (the command, default cpgwalk), THREADS (env threads, default 1: the
# two tracks share the machine's 2 cores), TOTAL_STEPS, SWITCH_PHYSICS (with a resume: train
# under this physics preset from now on, recorded in the run's physics_switches; e.g.
# dt200_fast, whose proofs are ../physics_fast/).
# Stop losslessly at the next checkpoint: pkill -USR1 -f "cpgwalk train --(resume|fork-from) .*tracks/TRACK"
# (robust_sa: its run folder is robust_sa_b32k_cpp; the fork command names it in --run-dir)
set -euo pipefail
cd "$(dirname "$0")"
track="${1:?usage: launch.sh paper|robust}"
CPGWALK="${CPGWALK:-cpgwalk}"
SOURCE_COMMIT=d87dba3
SOURCE=docs/results/long_run/b_psl_kl_g999
case "$track" in
  paper) name=paper_b32k
         fork=(--steps-per-env 4096 --minibatches 16) ;;
  robust) name=robust_b32k
         # Table I's conditions, with variety: (a)-(d) two envs each; pushes every U[3, 5] s of
         # U[F/2, F] N, F from 400 N by a curriculum (+-25 N per checkpoint, 400-600 N, target
         # 5 % falls within 2 s of a push); 10 % observation noise.
         fork=(--steps-per-env 4096 --minibatches 16 --scenario a b c d a b c d --observation-noise 0.1
               --push-force-n 400 --push-force-min-fraction 0.5 --push-interval-jitter-s 1.0
               --push-curriculum-max-n 600 --push-curriculum-step-n 25 --push-curriculum-target 0.05) ;;
  robust_sa) ;;
  *) echo "launch.sh: unknown track '$track' (paper, robust, robust_sa)" >&2; exit 2 ;;
esac
here="$(pwd)"
if [ "$track" = robust_sa ]; then
  live=robust_sa_b32k_cpp
  if [ -f "$live/checkpoint.pt" ]; then
    nohup "$CPGWALK" train --resume "$here/$live" --total-steps "${TOTAL_STEPS:-100000000}" \
      --num-threads "${THREADS:-1}" --ray none --quiet >> "$live.log" 2>&1 &
  else
    src="$(mktemp -d)"
    git -C "$(git rev-parse --show-toplevel)" archive 416df81 docs/results/tracks/robust_b32k_cpp/checkpoint.pt \
      docs/results/tracks/robust_b32k_cpp/progress.csv docs/results/tracks/robust_b32k_cpp/config.json | tar -x -C "$src"
    nohup "$CPGWALK" train --fork-from "$src/docs/results/tracks/robust_b32k_cpp" --run-dir "$here/$live" \
      --step-adjustment-gain 0.5 --step-adjustment-deadband-m 0.03 --total-steps "${TOTAL_STEPS:-100000000}" \
      --num-threads "${THREADS:-1}" --ray none --quiet >> "$live.log" 2>&1 &
  fi
  echo "launched $live (pid $!), log $(pwd)/$live.log"
  exit 0
fi
# Second leg: the policy acts in C++ (--rollout cpp, 1.4x the samples/s on this machine, the
# same learning within tolerance: tests/python/test_cpp_rollout.py). Not resumable across the
# switch, so the leg is a fork of the first leg's last checkpoint, recorded in its config.
live="${name}_cpp"
if [ -f "$live/checkpoint.pt" ]; then
  switch=()
  [ -n "${SWITCH_PHYSICS:-}" ] && switch=(--switch-physics "$SWITCH_PHYSICS")
  nohup "$CPGWALK" train --resume "$here/$live" --total-steps "${TOTAL_STEPS:-100000000}" \
    --num-threads "${THREADS:-1}" --ray none --quiet ${switch[@]+"${switch[@]}"} >> "$live.log" 2>&1 &
  name="$live"
elif [ -f "$name/checkpoint.pt" ]; then
  nohup "$CPGWALK" train --fork-from "$here/$name" --run-dir "$here/$live" --rollout cpp \
    --total-steps "${TOTAL_STEPS:-100000000}" --num-threads "${THREADS:-1}" --ray none --quiet >> "$live.log" 2>&1 &
  name="$live"
else
  src="$(mktemp -d)"
  git -C "$(git rev-parse --show-toplevel)" archive "$SOURCE_COMMIT" "$SOURCE/checkpoint.pt" "$SOURCE/progress.csv" \
    "$SOURCE/config.json" | tar -x -C "$src"
  nohup "$CPGWALK" train --fork-from "$src/$SOURCE" --run-dir "$here/$name" \
    --total-steps "${TOTAL_STEPS:-100000000}" "${fork[@]}" --snapshot-every-steps 2500000 \
    --num-threads "${THREADS:-1}" --ray none --workers 1 --quiet >> "$name.log" 2>&1 &
fi
echo "launched $name (pid $!), log $(pwd)/$name.log"
