"""The sample-efficiency experiment (the paper's evolution figure): PPO, PPO+MSL and
PPO+PSL over batch sizes and seeds; average reward per episode against time steps, each
run dotted and the mean solid. Runs go one after another, in local processes, or over a
Ray cluster (`ray_address`; Ray is only imported then)."""
from __future__ import annotations

import itertools
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Optional, Sequence

from ..files import write_atomic



def check_same_sweep(out_dir: Path, specs: list[dict]) -> None:
    """A sweep resumes in its folder only with the same settings: its runs are reused (a
    finished run is not rerun), so other settings would mix old runs into a new figure."""
    path = out_dir / "sweep.json"
    if not path.exists():
        return
    try:
        old = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise ValueError(f"--out-dir {out_dir}: {path.name} is not readable ({e}); use another --out-dir") from None
    # Compared by run name and config (the folder may be written another way: relative, absolute).
    runs = lambda ss: {Path(x.get("run_dir", "")).name: x.get("config") for x in ss if isinstance(x, dict)}  # noqa: E731
    ours, theirs = runs(specs), (runs(old) if isinstance(old, list) else {})
    if ours != theirs:
        diff = sorted({k for name, cfg in ours.items() for k, v in cfg.items()
                       if (theirs.get(name) or {}).get(k, object()) != v})
        if set(ours) != set(theirs):
            diff.insert(0, "the set of runs")
        raise ValueError(f"--out-dir {out_dir}: holds a sweep with other settings (differing: {', '.join(diff)}); "
                         "rerun with the same settings to resume it, or use another --out-dir")


def _run_one(spec: dict) -> dict:
    from .config import TrainConfig
    from .trainer import Trainer
    run_dir = Path(spec["run_dir"])
    cfg = TrainConfig(**spec["config"]).validate()
    resume = (run_dir / "checkpoint.pt").exists()
    trainer = Trainer(cfg, run_dir, resume=resume, quiet=True)
    trainer.run()
    return {"run_dir": str(run_dir), "steps": trainer.steps_done, "wall_s": trainer.wall_s}


def run_sweep(out_dir: Path, algorithms: Sequence[str], steps_per_env: Sequence[int], seeds: Sequence[int],
              total_steps: int, scenario: str = "b", num_envs: int = 8, parallel: int = 1,
              ray_address: Optional[str] = None, weight_msl: float = 0.1, weight_psl: float = 0.01) -> dict:
    from .config import ALGORITHMS, TrainConfig
    for a in algorithms:
        if a not in ALGORITHMS:
            raise ValueError(f"unknown algorithm '{a}' (choose from {list(ALGORITHMS)})")
    if not 1 <= parallel <= 64:
        raise ValueError(f"--parallel must be in [1, 64] worker processes, got {parallel}")
    out_dir = Path(out_dir)
    specs = []
    for algo, batch, seed in itertools.product(algorithms, steps_per_env, seeds):
        cfg = TrainConfig(scenario=scenario, algorithm=algo, seed=seed, total_steps=total_steps,
                          num_envs=num_envs, num_threads=1, steps_per_env=batch,
                          symmetry_weight={"ppo": 0.0, "ppo+msl": weight_msl, "ppo+psl": weight_psl}[algo],
                          checkpoint_every=10, tensorboard=False).validate()
        specs.append({"run_dir": str(out_dir / f"{algo}-b{batch}-s{seed}"), "config": json.loads(cfg.to_json())})
    check_same_sweep(out_dir, specs)
    out_dir.mkdir(parents=True, exist_ok=True)
    write_atomic(out_dir / "sweep.json", json.dumps(specs, indent=2))
    if ray_address:
        from .distributed import connect, import_ray
        ray = import_ray("--ray")
        owns_ray = connect(ray, ray_address)  # 'local': on 127.0.0.1 only, as for train and evaluate
        try:
            remote = ray.remote(num_cpus=1)(_run_one)
            results = ray.get([remote.remote(s) for s in specs])
        finally:
            if owns_ray:
                ray.shutdown()
    elif parallel > 1:
        with ProcessPoolExecutor(max_workers=parallel) as pool:
            results = list(pool.map(_run_one, specs))
    else:
        results = [_run_one(s) for s in specs]
    png = out_dir / "evolution.png"
    from ..viz.plots import evolution_figure
    evolution_figure(specs, png)
    return {"runs": results, "figure": str(png)}
