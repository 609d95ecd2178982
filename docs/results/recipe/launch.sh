#!/usr/bin/env bash
# The recipe study of issue 12: four 3M-step PPO+PSL runs on (b), one process each with
# its envs on one C++ thread (four processes keep both cores busy). Each run folder sits
# beside this script; rerunning resumes every run from its checkpoint. Stop them with
# (extended regex: a fresh start and a resume, not the long run b_psl or other studies)
#   pkill -TERM -f "cpgwalk train (--resume|--config) (control|gamma0995|batch4096|std0\.1)( |\.json)"
# (background jobs of a script ignore Ctrl-C's SIGINT); each resumes exactly from its
# last checkpoint.
set -euo pipefail
cd "$(dirname "$0")"
for name in control gamma0995 batch4096 std0.1; do
  if [ -f "$name/checkpoint.pt" ]; then
    nohup cpgwalk train --resume "$name" --quiet > "$name.log" 2>&1 &
  else
    nohup cpgwalk train --config "$name.json" --run-dir "$name" --quiet > "$name.log" 2>&1 &
  fi
done
