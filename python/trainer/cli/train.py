"""The learning commands: train, export-policy and sweep."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ..files import check_output_dir, check_output_file
from ..paths import SHIPPED_POLICY
from .common import seed_type


# Config field <- train flag (argparse dest, flag as typed).
TRAIN_FLAGS = {"scenario": ("scenario", "--scenario"), "algorithm": ("algorithm", "--algorithm"),
               "symmetry_weight": ("weight", "--weight"), "seed": ("seed", "--seed"),
               "total_steps": ("total_steps", "--total-steps"), "num_envs": ("num_envs", "--num-envs"),
               "num_threads": ("threads", "--threads"), "steps_per_env": ("steps_per_env", "--steps-per-env"),
               "epochs": ("epochs", "--epochs"), "minibatches": ("minibatches", "--minibatches"),
               "learning_rate": ("lr", "--lr"), "lr_schedule": ("lr_schedule", "--lr-schedule"),
               "checkpoint_every": ("checkpoint_every", "--checkpoint-every"),
               "entropy_coef": ("entropy", "--entropy"), "hidden": ("hidden", "--hidden"),
               "ray": ("ray", "--ray"), "workers": ("workers", "--workers")}
# Where the rollouts run, not what they are: these may change when a run is resumed.
RESUME_FLAGS = ("total_steps", "ray", "workers")


def _config_from_args(args: argparse.Namespace):
    from ..rl.config import ConfigError, TrainConfig
    cfg = TrainConfig.load(Path(args.config)) if args.config else TrainConfig()
    given = {}
    for field_name, (dest, flag) in TRAIN_FLAGS.items():
        v = getattr(args, dest)
        if v is not None:
            setattr(cfg, field_name, v)
            given[field_name] = flag
    try:
        return cfg.validate()
    except ConfigError as e:
        if e.field in given:  # say which flag set it
            raise ConfigError(f"{given[e.field]}: {e}", field=e.field) from None
        raise


def _check_resume_flags(args: argparse.Namespace) -> None:
    """--resume continues a run with its own config: flags that would change it are an
    error, not silently dropped. --total-steps (a new budget), --ray, --workers and --quiet
    apply."""
    from ..rl.config import ConfigError
    ignored = [flag for field_name, (dest, flag) in TRAIN_FLAGS.items()
               if field_name not in RESUME_FLAGS and getattr(args, dest) is not None]
    ignored += [flag for dest, flag in (("config", "--config"), ("run_dir", "--run-dir")) if getattr(args, dest)]
    if ignored:
        raise ConfigError(f"--resume continues {args.resume} with the config it was started with; "
                          f"{', '.join(ignored)} cannot change it (only --total-steps, --ray, --workers and --quiet apply). "
                          "Start a new run (--run-dir) to train with other settings")


def _train(args: argparse.Namespace) -> int:
    # The local Trainer, or with --ray (or 'ray' in the config) the distributed one.
    from ..rl.distributed import make_trainer
    trainer = None
    try:
        if args.resume:
            _check_resume_flags(args)
            trainer = make_trainer(None, Path(args.resume), resume=True, quiet=args.quiet, ray=args.ray,
                                   workers=args.workers, total_steps=args.total_steps)
            print(f"cpgwalk train: resuming {trainer.run_dir} at update {trainer.updates_done} "
                  f"({trainer.steps_done} of {trainer.config.total_steps} steps)", file=sys.stderr)
        else:
            cfg = _config_from_args(args)
            run = Path(args.run_dir) if args.run_dir else Path("runs") / f"{cfg.scenario_label}-{cfg.algorithm}-s{cfg.seed}"
            trainer = make_trainer(cfg, check_output_dir(run, "--run-dir"), quiet=args.quiet)
        row = trainer.run()
    except KeyboardInterrupt:
        # Checkpoints are atomic and the envs are reset right after each one, so resuming
        # from the last checkpoint is exact whatever the moment of the interruption.
        msg = "\ncpgwalk train: interrupted"
        if trainer is not None:
            msg += f" at update {trainer.updates_done}"
            if trainer.checkpoint_update is not None:
                msg += (f"; the checkpoint of update {trainer.checkpoint_update} is in {trainer.run_dir}: "
                        f"`cpgwalk train --resume {trainer.run_dir}` continues exactly from it")
            else:
                msg += (f"; no checkpoint yet: `cpgwalk train --resume {trainer.run_dir}` starts the run "
                        "again from the beginning")
        print(msg, file=sys.stderr)
        return 130
    summary = {"run_dir": str(trainer.run_dir), "steps": trainer.steps_done,
               "updates": trainer.updates_done, "wall_s": round(trainer.wall_s, 1),
               "best_reward_per_episode": trainer.best_reward,
               "last": {k: row.get(k) for k in ("reward_per_episode", "episode_s", "samples_per_s")}}
    if hasattr(trainer, "transfer_summary"):
        summary["distributed"] = trainer.transfer_summary()
    print(json.dumps(summary, indent=2))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from ..rl.sweep import run_sweep
    result = run_sweep(out_dir=check_output_dir(args.out_dir, "--out-dir"), algorithms=args.algorithms, steps_per_env=args.steps_per_env,
                       seeds=args.seeds, total_steps=args.total_steps, scenario=args.scenario,
                       num_envs=args.num_envs, parallel=args.parallel, ray_address=args.ray,
                       weight_msl=args.weight_msl, weight_psl=args.weight_psl)
    print(json.dumps(result, indent=2))
    return 0


def _export(args: argparse.Namespace) -> int:
    from ..rl.export import export_mlp_text
    src = SHIPPED_POLICY if args.policy == "shipped" else Path(args.policy)
    out = export_mlp_text(src, check_output_file(args.out, "--out"))
    print(json.dumps({"policy": str(src), "exported": str(out)}))
    return 0


def add_commands(sub) -> None:
    x = sub.add_parser("export-policy", help="write a policy as plain text for the C++ binary (cpgwalk-gait --policy)")
    x.add_argument("policy", help="policy .pt file, or 'shipped'")
    x.add_argument("--out", required=True, help="text file to write")
    x.set_defaults(func=_export)

    t = sub.add_parser("train", help="train a residual policy with PPO, PPO+MSL or PPO+PSL")
    t.add_argument("--config", help="JSON file with TrainConfig fields (flags override it)")
    t.add_argument("--scenario", help="a, b (the paper's), c or d")
    t.add_argument("--algorithm", choices=["ppo", "ppo+msl", "ppo+psl"])
    t.add_argument("--weight", type=float, help="symmetry loss weight w")
    t.add_argument("--seed", type=seed_type)
    t.add_argument("--total-steps", type=int, help="environment steps over all envs")
    t.add_argument("--num-envs", type=int, help="environments (the paper's threads)")
    t.add_argument("--threads", type=int, help="C++ threads stepping them")
    t.add_argument("--steps-per-env", type=int, help="batch size per env per update")
    t.add_argument("--epochs", type=int)
    t.add_argument("--minibatches", type=int)
    t.add_argument("--lr", type=float)
    t.add_argument("--lr-schedule", choices=["constant", "linear", "kl"])
    t.add_argument("--entropy", type=float, help="entropy coefficient")
    t.add_argument("--hidden", type=int, nargs="+", help="hidden layer sizes, e.g. 64 64")
    t.add_argument("--checkpoint-every", type=int, help="updates between checkpoints")
    t.add_argument("--run-dir", help="where to write the run (default runs/<scenario>-<algo>-s<seed>)")
    t.add_argument("--resume", metavar="RUN", help="continue the run in this folder where it stopped, with its "
                   "own config; only --total-steps (a larger budget), --ray, --workers and --quiet may be given with it")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.add_argument("--ray", metavar="ADDRESS", help="collect rollouts on this Ray cluster: 'auto', 'local' "
                   "(a one-machine cluster started here), HOST:PORT or ray://HOST:10001; 'none' trains "
                   "locally (with --resume)")
    t.add_argument("--workers", type=int, help="Ray rollout workers (>= 1, must divide num_envs; default 1)")
    t.set_defaults(func=_train)



def add_sweep(sub) -> None:
    s = sub.add_parser("sweep", help="PPO vs PPO+MSL vs PPO+PSL over batch sizes and seeds (the evolution figure)")
    s.add_argument("--out-dir", default="runs/sweep")
    s.add_argument("--algorithms", nargs="+", default=["ppo", "ppo+msl", "ppo+psl"])
    s.add_argument("--steps-per-env", type=int, nargs="+", default=[256, 128, 64],
                   help="batch sizes per env (the paper: 16k 8k 4k per thread)")
    s.add_argument("--seeds", type=seed_type, nargs="+", default=[0, 1])
    s.add_argument("--total-steps", type=int, default=100_000)
    s.add_argument("--scenario", default="b")
    s.add_argument("--num-envs", type=int, default=8)
    s.add_argument("--parallel", type=int, default=1, help="local worker processes")
    s.add_argument("--ray", metavar="ADDRESS", help="distribute the runs over this Ray cluster")
    s.add_argument("--weight-msl", type=float, default=0.1)
    s.add_argument("--weight-psl", type=float, default=0.01)
    s.set_defaults(func=_sweep)
