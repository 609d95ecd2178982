#!/usr/bin/env bash
# Issue 13's study: PPO, PPO+MSL and PPO+PSL on (b), seeds 1-3, 5M steps each, at the
# recipe the recipe study chose (docs/results/recipe/). One process per run, its envs on
# one C++ thread. Each run folder sits beside its config (<run>.json -> <run>/); rerunning
# this script resumes every unfinished run from its checkpoint. PPO+PSL seed 1 is not here:
# it is the first 5M steps of the long run (docs/results/long_run/), the same config and
# seed with a larger budget (constant learning rate: the budget changes nothing before it).
# Stop them at their next checkpoint, losing nothing (extended regex: a fresh start and a
# resume, not the long run b_psl):
#   pkill -USR1 -f "cpgwalk train (--resume|--config) (ppo|msl|psl)_seed[0-9]"
# -TERM instead stops them at once; each resumes exactly from its last checkpoint either
# way, -TERM losing the updates since it (up to checkpoint_every).
set -euo pipefail
cd "$(dirname "$0")"
for config in *_seed*.json; do
  name="${config%.json}"
  if [ -f "$name/checkpoint.pt" ]; then
    steps=$(python -c "import json,sys; print(json.load(open('$name/config.json'))['total_steps'])")
    done_steps=$(tail -1 "$name/progress.csv" | cut -d, -f2)
    [ "$done_steps" -ge "$steps" ] && continue
    nohup cpgwalk train --resume "$name" --quiet > "$name.log" 2>&1 &
  else
    nohup cpgwalk train --config "$config" --run-dir "$name" --quiet > "$name.log" 2>&1 &
  fi
done
