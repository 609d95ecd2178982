"""Issue 27's same-learning measurement: one config trained on each rollout path (the
policy acting in torch, `rollout: python`, or in the C++ env, `rollout: cpp`) over
several seeds; the C++ path learns the same if its curves lie within the seed-to-seed
spread of the Python path's.

    python tools/rollout_paths_study.py train --config configs/coman_b_ppo_psl.json \
        --seeds 1 2 3 --total-steps 3000000 --out runs/rollout_paths [--physics dt200_rows]
    python tools/rollout_paths_study.py report --out runs/rollout_paths [--json summary.json]

`train` runs the 2 x seeds runs one after another, each in OUT/<path>-s<seed> (a run
that has a checkpoint is resumed, so the command can be stopped and started again).
`report` reads their progress.csv files and, on a common grid of steps, compares the
mean training reward per episode (and episode length) of the C++ runs with the Python
runs' band: the Python seeds' mean +- 2 of their standard deviations, and their min-max.
Its verdict: the fraction of the grid where the C++ mean is inside the band (the spread of
seed means, as a two-sample comparison would use it: the band's half-width is scaled by
sqrt(1/n_py + 1/n_cpp) against one seed's sd).

The runs take hours on 2 cores (3M steps at ~2,400 samples/s is ~20 min per run with
nothing else running, 6 runs); take them when the machine is free.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import sys
from pathlib import Path

import numpy as np

PATHS = ("python", "cpp")


def run_dir(out: Path, path: str, seed: int) -> Path:
    return out / f"{path}-s{seed}"


def train(args: argparse.Namespace) -> int:
    from cpgwalk.rl.config import TrainConfig
    from cpgwalk.rl.trainer import Trainer
    base = TrainConfig.load(Path(args.config))
    changes = {"total_steps": args.total_steps, "tensorboard": False}
    if args.physics:
        changes["physics_preset"] = args.physics
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for seed in args.seeds:
        for path in PATHS:  # interleaved: a change of machine load hits both paths alike
            d = run_dir(out, path, seed)
            cfg = dataclasses.replace(base, seed=seed, rollout=path, **changes).validate()
            if (d / "policy.pt").exists():
                continue  # finished
            resume = (d / "checkpoint.pt").exists()
            print(f"{'resuming' if resume else 'training'} {d}", file=sys.stderr, flush=True)
            t = Trainer(None if resume else cfg, d, resume=resume, quiet=True,
                        changes={"total_steps": args.total_steps} if resume else None)
            t.run()
    return 0


def read_curve(d: Path, field: str) -> tuple[np.ndarray, np.ndarray]:
    with open(d / "progress.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r[field] not in ("", "nan")]
    return np.array([float(r["steps"]) for r in rows]), np.array([float(r[field]) for r in rows])


def compare(out: Path, field: str, points: int = 50) -> dict:
    runs = {p: sorted(out.glob(f"{p}-s*")) for p in PATHS}
    if any(len(v) < 2 for v in runs.values()):
        have = ", ".join(f"{p}: {len(v)}" for p, v in runs.items())
        raise ValueError(f"{out}: needs at least 2 seeds of each path ({have})")
    curves = {p: [read_curve(d, field) for d in v] for p, v in runs.items()}
    end = min(s[-1] for v in curves.values() for s, _ in v)
    start = max(s[0] for v in curves.values() for s, _ in v)
    grid = np.linspace(start, end, points)
    # Each curve smoothed over 10 updates first: the band is about learning, not update noise.
    smooth = lambda y: np.convolve(y, np.ones(10) / 10, mode="same") if y.size >= 10 else y  # noqa: E731
    on_grid = {p: np.array([np.interp(grid, s, smooth(y)) for s, y in v]) for p, v in curves.items()}
    py, cpp = on_grid["python"], on_grid["cpp"]
    py_mean, py_sd, cpp_mean = py.mean(0), py.std(0, ddof=1), cpp.mean(0)
    half = 2.0 * py_sd * math.sqrt(1.0 / py.shape[0] + 1.0 / cpp.shape[0])
    inside = np.abs(cpp_mean - py_mean) <= half
    in_range = (cpp_mean >= py.min(0)) & (cpp_mean <= py.max(0))
    return {"field": field, "seeds": {p: [d.name for d in v] for p, v in runs.items()}, "steps": grid.tolist(),
            "python_mean": py_mean.tolist(), "python_sd": py_sd.tolist(), "cpp_mean": cpp_mean.tolist(),
            "fraction_inside_2sd_band": float(inside.mean()), "fraction_inside_python_min_max": float(in_range.mean()),
            "final": {"python_mean": float(py_mean[-1]), "python_sd": float(py_sd[-1]),
                      "cpp_mean": float(cpp_mean[-1])}}


def report(args: argparse.Namespace) -> int:
    out = Path(args.out)
    summary = {f: compare(out, f) for f in ("reward_per_episode", "episode_s")}
    for f, r in summary.items():
        print(f"{f}: C++ mean inside the Python seeds' 2-sd band on {100 * r['fraction_inside_2sd_band']:.0f}% of the "
              f"grid, inside their min-max on {100 * r['fraction_inside_python_min_max']:.0f}%; at the end python "
              f"{r['final']['python_mean']:.3f} +- {r['final']['python_sd']:.3f}, cpp {r['final']['cpp_mean']:.3f}")
    if args.json:
        Path(args.json).write_text(json.dumps(summary, indent=2))
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)
    t = sub.add_parser("train", help="the runs, one after another (resumable)")
    t.add_argument("--config", required=True, help="a TrainConfig JSON (e.g. configs/coman_b_ppo_psl.json)")
    t.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    t.add_argument("--total-steps", type=int, default=3_000_000)
    t.add_argument("--physics", help="physics preset (default: the config's)")
    t.add_argument("--out", required=True)
    t.set_defaults(func=train)
    r = sub.add_parser("report", help="compare the curves of the runs in --out")
    r.add_argument("--out", required=True)
    r.add_argument("--json", help="also write the comparison here")
    r.set_defaults(func=report)
    args = p.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
