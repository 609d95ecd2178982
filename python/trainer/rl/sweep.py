"""The sample-efficiency experiment (the paper's evolution figure): PPO, PPO+MSL and
PPO+PSL over batch sizes and seeds; average reward per episode against time steps, each
run dotted and the mean solid. Runs go one after another, in local processes, or over a
Ray cluster (`ray_address`; Ray is only imported then)."""
from __future__ import annotations

import itertools
import json
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

from ..files import write_atomic
from ..settings import setting
from ..envs.shared_settings import num_envs, ray, scenario, seed, total_steps
from .config import ALGORITHMS
from .sweep_grid import SETTABLE, label


@dataclass
class SweepSettings:
    """A sweep: the grid of algorithms x batch sizes x seeds (x the --set axes), what every
    run shares, and how the runs are spread. The flags of `cpgwalk sweep`."""
    out_dir: str = setting("runs/sweep", help="the sweep's folder: a run folder each, sweep.json, evolution.png")
    algorithm: list[str] = setting(help="the algorithms run (a grid axis)", factory=lambda: list(ALGORITHMS),
                                   choices=ALGORITHMS, aliases=["--algorithms"])
    steps_per_env: list[int] = setting(help="batch sizes per env (a grid axis; the paper: 16k 8k 4k per thread)",
                                       factory=lambda: [256, 128, 64])
    seed: list[int] = setting(help="run seeds (a grid axis)", factory=lambda: [0, 1], kind="seed",
                              aliases=["--seeds"])
    total_steps: int = total_steps(100_000, detail="per run")
    scenario: str = scenario("b")
    num_envs: int = num_envs(8, detail="per run")
    parallel: int = setting(1, help="local worker processes")
    ray: Optional[str] = ray(None, of="the sweep's runs, one task each")
    weight_msl: float = setting(0.1, help="the symmetry weight of the ppo+msl runs")
    weight_psl: float = setting(0.01, help="the symmetry weight of the ppo+psl runs")
    set: list[str] = setting(help="any other training setting (a `cpgwalk train` flag's field): one value for "
                             "every run, or several separated by commas, a grid axis (run folders named after "
                             "its values; --set may be repeated); a list value's elements separated by spaces, e.g. --set "
                             "learning_rate=3e-4,1e-3 \"hidden=64 64\" (fields: " + ", ".join(SETTABLE) + ")",
                             factory=list, metavar="FIELD=V1,V2", kind="repeatable")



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


def sweep_specs(out_dir: Path, algorithms: Sequence[str], steps_per_env: Sequence[int], seeds: Sequence[int],
                total_steps: int, scenario: str, num_envs: int, weight_msl: float, weight_psl: float,
                axes: Optional[dict[str, list]] = None) -> list[dict]:
    """The sweep's runs: {"run_dir", "config"} of each point of the grid, each config
    validated (a bad value is refused by field before any run starts)."""
    from .config import TrainConfig
    out_dir, axes = Path(out_dir), dict(axes or {})
    unknown = sorted(set(axes) - set(SETTABLE))
    if unknown:
        raise ValueError(f"--set {', '.join(unknown)}: not a setting a sweep may set (accepted: {', '.join(SETTABLE)})")
    named = [k for k, v in axes.items() if len(v) > 1]  # the grid axes: in the run folders' names
    specs = []
    for algo, batch, seed_, *values in itertools.product(algorithms, steps_per_env, seeds, *axes.values()):
        given = dict(zip(axes, values))
        base = dict(scenario=scenario, algorithm=algo, seed=seed_, total_steps=total_steps, num_envs=num_envs,
                    num_threads=1, steps_per_env=batch, checkpoint_every=10, tensorboard=False,
                    symmetry_weight={"ppo": 0.0, "ppo+msl": weight_msl, "ppo+psl": weight_psl}[algo])
        cfg = TrainConfig(**{**base, **given}).validate()
        name = f"{algo}-b{batch}-s{seed_}" + "".join(f"-{k}{label(given[k])}" for k in named)
        specs.append({"run_dir": str(out_dir / name), "config": json.loads(cfg.to_json())})
    return specs


def run_sweep(out_dir: Path, algorithms: Sequence[str], steps_per_env: Sequence[int], seeds: Sequence[int],
              total_steps: int, scenario: str = SweepSettings.scenario, num_envs: int = SweepSettings.num_envs,
              parallel: int = SweepSettings.parallel, ray_address: Optional[str] = None,
              weight_msl: float = SweepSettings.weight_msl, weight_psl: float = SweepSettings.weight_psl,
              axes: Optional[dict[str, list]] = None) -> dict:
    """axes: {TrainConfig field: its values} (sweep_grid.grid of the --set entries): one
    value sets the field in every run, several are a grid axis, named in the runs' folders."""
    for a in algorithms:
        if a not in ALGORITHMS:
            raise ValueError(f"unknown algorithm '{a}' (choose from {list(ALGORITHMS)})")
    if not 1 <= parallel <= 64:
        raise ValueError(f"--parallel must be in [1, 64] worker processes, got {parallel}")
    out_dir = Path(out_dir)
    specs = sweep_specs(out_dir, algorithms, steps_per_env, seeds, total_steps, scenario, num_envs,
                        weight_msl, weight_psl, axes)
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
