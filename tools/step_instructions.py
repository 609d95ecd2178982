"""One-off script (a measurement behind docs/physics_speed.md, not part of the package).

Instructions per learning-env step under two or more physics presets, counted by
valgrind's callgrind (repeatable whatever else the machine runs, unlike a timing): one env,
zero residuals (the baseline), `--steps` control steps after the reset, only inside
`LocomotionEnv::step`; and the share of the step in the functions that matter for speed.

    python tools/step_instructions.py --presets dt200_rows dt200_pruned --scenarios a b c d \
        --steps 300 --json docs/results/benchmarks/2026-12-21/step_instructions.json
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

# Functions whose inclusive share of the step is reported (callgrind's demangled names).
WATCHED = {
    "collision detection": "btCollisionWorld::performDiscreteCollisionDetection",
    "articulated passes, one per solver row": "btMultiBody::calcAccelerationDeltasMultiDof",
    "contact rows set-up": "btMultiBodyConstraintSolver::convertMultiBodyContact",
    "leg servo rows set-up": "cpgwalk::sim::ServoRows::createConstraintRows",
    "servo (tree dynamics, stable PD, rows' responses)": "cpgwalk::sim::MultiBodyRobot::apply_servos",
    "solver iterations": "btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyIterations",
    "walk engine": "cpgwalk::engine::WalkEngine::update",
}

CHILD = """
import sys, numpy as np
from cpgwalk import _core
from cpgwalk.paths import coman_urdf
preset, scenario, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
env = _core.BatchedEnv(scenario, 1, 1, 0, physics_preset=preset, model_path=coman_urdf())
env.reset(0)
action = np.zeros((1, _core.ACTION_SIZE), np.float32)
for _ in range(steps):
    env.step(action)
"""


def count(preset: str, scenario: str, steps: int, workdir: Path) -> dict:
    out = workdir / f"cg_{scenario}_{preset}.out"
    child = workdir / "child.py"
    child.write_text(CHILD)
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", "--collect-atstart=no",
                    "--toggle-collect=cpgwalk::sim::LocomotionEnv::step*", sys.executable, str(child),
                    preset, scenario, str(steps)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    total = int(re.search(r"^summary: (\d+)", out.read_text(), re.M).group(1))
    annotated = subprocess.run(["callgrind_annotate", "--inclusive=yes", str(out)], check=True,
                               capture_output=True, text=True).stdout
    shares = {}
    for label, name in WATCHED.items():
        m = re.search(r"^\s*([\d,]+) \(\s*[\d.]+%\)\s+\S*?" + re.escape(name) + r"\(", annotated, re.M)
        shares[label] = int(m.group(1).replace(",", "")) / total if m else 0.0
    return {"instructions_per_step": total / steps, "shares": shares}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[1])
    p.add_argument("--presets", nargs="+", default=["dt200_rows", "dt200_pruned"])
    p.add_argument("--scenarios", nargs="+", default=["a", "b", "c", "d"])
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--json", help="also write the figures here")
    args = p.parse_args(argv)
    result: dict = {"steps": args.steps, "presets": args.presets, "scenarios": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for s in args.scenarios:
            result["scenarios"][s] = {pr: count(pr, s, args.steps, Path(tmp)) for pr in args.presets}
    base = args.presets[0]
    for s, by in result["scenarios"].items():
        for pr, r in by.items():
            rel = by[base]["instructions_per_step"] / r["instructions_per_step"]
            shares = ", ".join(f"{k} {100 * v:.1f} %" for k, v in r["shares"].items())
            print(f"({s}) {pr:14s} {r['instructions_per_step'] / 1e6:6.2f} M instructions/step "
                  f"({rel:.3f}x {base}'s speed); {shares}")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
