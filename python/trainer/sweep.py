"""The sample-efficiency experiment (the paper's evolution figure): PPO, PPO+MSL and
PPO+PSL over batch sizes and seeds; average reward per episode against time steps, each
run dotted and the mean solid. Runs go one after another, in local processes, or over a
Ray cluster (`ray_address`; Ray is only imported then)."""
from __future__ import annotations

import csv
import itertools
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Optional, Sequence

import numpy as np


def _run_one(spec: dict) -> dict:
    from .rl.config import TrainConfig
    from .rl.trainer import Trainer
    run_dir = Path(spec["run_dir"])
    cfg = TrainConfig(**spec["config"]).validate()
    resume = (run_dir / "checkpoint.pt").exists()
    trainer = Trainer(cfg, run_dir, resume=resume, quiet=True)
    trainer.run()
    return {"run_dir": str(run_dir), "steps": trainer.steps_done, "wall_s": trainer.wall_s}


def read_curve(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    steps, reward = [], []
    with open(Path(run_dir) / "progress.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["reward_per_episode"] not in ("", "nan"):
                steps.append(int(row["steps"]))
                reward.append(float(row["reward_per_episode"]))
    return np.asarray(steps), np.asarray(reward)


def plot_sweep(out_dir: Path, specs: Sequence[dict], png: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    batches = sorted({s["config"]["steps_per_env"] for s in specs}, reverse=True)
    algos = list(dict.fromkeys(s["config"]["algorithm"] for s in specs))
    colors = dict(zip(algos, ["tab:gray", "tab:blue", "tab:red", "tab:green"]))
    fig, axes = plt.subplots(1, len(batches), figsize=(5 * len(batches), 3.8), squeeze=False)
    for ax, batch in zip(axes[0], batches):
        for algo in algos:
            curves = []
            for s in specs:
                if s["config"]["steps_per_env"] == batch and s["config"]["algorithm"] == algo:
                    x, y = read_curve(Path(s["run_dir"]))
                    if len(x):
                        ax.plot(x / 1e3, y, ":", color=colors[algo], lw=1)
                        curves.append((x, y))
            if curves:
                grid = curves[0][0]
                ys = [np.interp(grid, x, y) for x, y in curves]
                ax.plot(grid / 1e3, np.mean(ys, axis=0), "-", color=colors[algo], lw=2, label=algo.upper())
        n_envs = specs[0]["config"]["num_envs"]
        ax.set_title(f"{batch} samples/env x {n_envs} envs")
        ax.set_xlabel("time steps (x1000)")
        ax.set_ylabel("average reward per episode")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def run_sweep(out_dir: Path, algorithms: Sequence[str], steps_per_env: Sequence[int], seeds: Sequence[int],
              total_steps: int, scenario: str = "b", num_envs: int = 8, parallel: int = 1,
              ray_address: Optional[str] = None, weight_msl: float = 0.1, weight_psl: float = 0.01) -> dict:
    from .rl.config import ALGORITHMS, TrainConfig
    for a in algorithms:
        if a not in ALGORITHMS:
            raise ValueError(f"unknown algorithm '{a}' (choose from {list(ALGORITHMS)})")
    if parallel < 1:
        raise ValueError(f"parallel must be >= 1, got {parallel}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    specs = []
    for algo, batch, seed in itertools.product(algorithms, steps_per_env, seeds):
        cfg = TrainConfig(scenario=scenario, algorithm=algo, seed=seed, total_steps=total_steps,
                          num_envs=num_envs, num_threads=1, steps_per_env=batch,
                          symmetry_weight={"ppo": 0.0, "ppo+msl": weight_msl, "ppo+psl": weight_psl}[algo],
                          checkpoint_every=10, tensorboard=False).validate()
        specs.append({"run_dir": str(out_dir / f"{algo}-b{batch}-s{seed}"), "config": json.loads(cfg.to_json())})
    (out_dir / "sweep.json").write_text(json.dumps(specs, indent=2))
    if ray_address:
        import ray  # noqa: PLC0415  (only for cluster runs)
        ray.init(address=ray_address)
        remote = ray.remote(num_cpus=1)(_run_one)
        results = ray.get([remote.remote(s) for s in specs])
    elif parallel > 1:
        with ProcessPoolExecutor(max_workers=parallel) as pool:
            results = list(pool.map(_run_one, specs))
    else:
        results = [_run_one(s) for s in specs]
    png = out_dir / "evolution.png"
    plot_sweep(out_dir, specs, png)
    return {"runs": results, "figure": str(png)}
