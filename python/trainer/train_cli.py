"""The learning commands of the console tool: train, play and sweep."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

SHIPPED_POLICY = Path(__file__).resolve().parent / "policies" / "coman_b_ppo_psl.pt"


def _config_from_args(args: argparse.Namespace):
    from .rl.config import TrainConfig
    cfg = TrainConfig.load(Path(args.config)) if args.config else TrainConfig()
    overrides = {"scenario": args.scenario, "algorithm": args.algorithm, "symmetry_weight": args.weight,
                 "seed": args.seed, "total_steps": args.total_steps, "num_envs": args.num_envs,
                 "num_threads": args.threads, "steps_per_env": args.steps_per_env, "epochs": args.epochs,
                 "minibatches": args.minibatches, "learning_rate": args.lr, "lr_schedule": args.lr_schedule,
                 "checkpoint_every": args.checkpoint_every, "entropy_coef": args.entropy,
                 "hidden": args.hidden, "ray": args.ray, "workers": args.workers}
    for k, v in overrides.items():
        if v is not None:
            setattr(cfg, k, v)
    return cfg.validate()


def _train(args: argparse.Namespace) -> int:
    # The local Trainer, or with --ray (or 'ray' in the config) the distributed one.
    from .rl.distributed import make_trainer
    if args.resume:
        trainer = make_trainer(None, Path(args.resume), resume=True, quiet=args.quiet, ray=args.ray,
                               workers=args.workers)
    else:
        cfg = _config_from_args(args)
        run = Path(args.run_dir) if args.run_dir else Path("runs") / f"{cfg.scenario}-{cfg.algorithm}-s{cfg.seed}"
        trainer = make_trainer(cfg, run, quiet=args.quiet)
    row = trainer.run()
    summary = {"run_dir": str(trainer.run_dir), "steps": trainer.steps_done,
               "updates": trainer.updates_done, "wall_s": round(trainer.wall_s, 1),
               "best_reward_per_episode": trainer.best_reward,
               "last": {k: row.get(k) for k in ("reward_per_episode", "episode_s", "samples_per_s")}}
    if hasattr(trainer, "transfer_summary"):
        summary["distributed"] = trainer.transfer_summary()
    print(json.dumps(summary, indent=2))
    return 0


def load_policy(name: str):
    """'baseline', 'shipped' (the default) or a policy file path."""
    from .envs import BaselinePolicy
    if name == "baseline":
        return BaselinePolicy(), "baseline"
    from .rl.policy_file import LoadedPolicy
    path = SHIPPED_POLICY if name == "shipped" else Path(name)
    if name == "shipped" and not path.is_file():
        raise FileNotFoundError(f"no shipped policy in this installation ({path}); pass --policy baseline or a file")
    return LoadedPolicy(path), str(path)


def _play(args: argparse.Namespace) -> int:
    from .play import play_episode
    policy, label = load_policy(args.policy)
    summary = play_episode(policy, args.scenario, seconds=args.seconds, seed=args.seed,
                           push_force_n=args.push, observation_noise=args.noise, replay=args.replay)
    summary["policy"] = label
    print(json.dumps(summary, indent=2))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from .sweep import run_sweep
    result = run_sweep(out_dir=Path(args.out_dir), algorithms=args.algorithms, steps_per_env=args.steps_per_env,
                       seeds=args.seeds, total_steps=args.total_steps, scenario=args.scenario,
                       num_envs=args.num_envs, parallel=args.parallel, ray_address=args.ray,
                       weight_msl=args.weight_msl, weight_psl=args.weight_psl)
    print(json.dumps(result, indent=2))
    return 0


def _export(args: argparse.Namespace) -> int:
    from .rl.export import export_mlp_text
    src = SHIPPED_POLICY if args.policy == "shipped" else Path(args.policy)
    out = export_mlp_text(src, Path(args.out))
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
    t.add_argument("--seed", type=int)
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
    t.add_argument("--resume", metavar="RUN", help="continue the run in this folder where it stopped")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.add_argument("--ray", metavar="ADDRESS", help="collect rollouts on this Ray cluster: 'auto', 'local' "
                   "(a one-machine cluster started here), HOST:PORT or ray://HOST:10001; 'none' trains "
                   "locally (with --resume)")
    t.add_argument("--workers", type=int, help="Ray rollout workers (>= 1, must divide num_envs; default 1)")
    t.set_defaults(func=_train)

    p = sub.add_parser("play", help="run a policy in a scenario, print a summary, write a replay")
    p.add_argument("--policy", default="shipped", help="'shipped' (default), 'baseline', or a policy .pt file")
    p.add_argument("--scenario", default="b")
    p.add_argument("--seconds", type=float, default=30.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--push", type=float, default=0.0, help="push force (N) every 4 s for 25 ms")
    p.add_argument("--noise", type=float, default=0.0, help="observation noise half-width (0.1 = +-10%%)")
    p.add_argument("--replay", help="write a self-contained HTML replay of the episode here")
    p.set_defaults(func=_play)

    s = sub.add_parser("sweep", help="PPO vs PPO+MSL vs PPO+PSL over batch sizes and seeds (the evolution figure)")
    s.add_argument("--out-dir", default="runs/sweep")
    s.add_argument("--algorithms", nargs="+", default=["ppo", "ppo+msl", "ppo+psl"])
    s.add_argument("--steps-per-env", type=int, nargs="+", default=[256, 128, 64],
                   help="batch sizes per env (the paper: 16k 8k 4k per thread)")
    s.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    s.add_argument("--total-steps", type=int, default=100_000)
    s.add_argument("--scenario", default="b")
    s.add_argument("--num-envs", type=int, default=8)
    s.add_argument("--parallel", type=int, default=1, help="local worker processes")
    s.add_argument("--ray", metavar="ADDRESS", help="distribute the runs over this Ray cluster")
    s.add_argument("--weight-msl", type=float, default=0.1)
    s.add_argument("--weight-psl", type=float, default=0.01)
    s.set_defaults(func=_sweep)
