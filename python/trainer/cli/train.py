"""The learning commands: train (one flag per TrainConfig field, generated), export-policy
and sweep."""
from __future__ import annotations

import argparse
import dataclasses
import json
import signal
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..files import check_distinct, check_output_dir, check_output_file
from ..paths import SHIPPED_POLICIES, named_policy_file
from ..envs.registry import PHYSICS_PRESETS
from ..rl.config import RESUMABLE, ConfigError, TrainConfig
from ..rl.sweep import SweepSettings
from ..settings import setting
from ..envs.shared_settings import quiet
from .flags import add_settings_flags, apply_defaults, flag_name, given_settings, typed_flag


# The flags that apply with --resume: the resumable fields' (config.RESUMABLE).
RESUME_FLAGS = ", ".join(flag_name(f) for f in RESUMABLE) + " and --quiet"


@dataclass
class TrainCommand:
    """Where a training run is and how it starts (TrainConfig is what it is)."""
    config: Optional[str] = setting(None, help="JSON file with TrainConfig fields (flags override it)")
    run_dir: Optional[str] = setting(None, help="where to write the run (not given: runs/<scenario>-<algo>-s<seed>)")
    resume: Optional[str] = setting(None, metavar="RUN", help="continue the run in this folder where it stopped, "
                                    f"with its own config; only {RESUME_FLAGS} (and --switch-physics) may be "
                                    "given with it")
    fork_from: Optional[str] = setting(None, metavar="RUN_OR_CHECKPOINT", help="start a new run (--run-dir) "
                                       "from this run's checkpoint (or a checkpoint file): its whole state and "
                                       "config, with the flags given changing the config; a fork that changes "
                                       "nothing continues the source exactly; the new run records what it came "
                                       "from and changed")
    switch_physics: Optional[str] = setting(None, metavar="PRESET", choices=PHYSICS_PRESETS,
                                            help="with --resume: train under this physics preset from the run's "
                                            "checkpoint on; the run records where it switched")
    quiet: bool = quiet()


@dataclass
class ExportCommand:
    out: str = setting(help="text file to write")


def _config_from_args(args: argparse.Namespace, base: TrainConfig | None = None) -> TrainConfig:
    """`base` (a fork's source config), else the config file's fields (or the defaults),
    overridden by the flags given."""
    if base is not None:
        cfg = dataclasses.replace(base)
    else:
        cfg = TrainConfig.load(Path(args.config)) if args.config else TrainConfig()
    given = given_settings(args, TrainConfig)
    for name, value in given.items():
        setattr(cfg, name, value)
    try:
        return cfg.validate()
    except ConfigError as e:
        if e.field in given:  # say which flag set it, as typed
            raise ConfigError(f"{typed_flag(args, e.field)}: {e}", field=e.field) from None
        raise


def _fork(args: argparse.Namespace) -> Path:
    """--fork-from: the new run folder written from the source checkpoint (rl/fork.py),
    its config the checkpoint's with the flags given applied; returned for resuming."""
    from ..rl.fork import base_config, fork_run, source_checkpoint
    clash = [flag for dest, flag in (("config", "--config"), ("resume", "--resume"),
                                     ("switch_physics", "--switch-physics")) if getattr(args, dest)]
    if clash:
        raise ConfigError(f"--fork-from starts a new run from the checkpoint's own config (flags change it); "
                          f"{', '.join(clash)} cannot be given with it")
    if not args.run_dir:
        raise ConfigError("--fork-from needs --run-dir: the new run's folder")
    path = source_checkpoint(Path(args.fork_from))
    state, base = base_config(path)
    cfg = _config_from_args(args, base)
    run = check_output_dir(Path(args.run_dir), "--run-dir")
    record = fork_run(path, state, base, cfg, run)
    changed = ", ".join(f"{k} {v[0]!r} -> {v[1]!r}" for k, v in record["changed"].items()) or "nothing"
    print(f"cpgwalk train: {run} forked from {path} at update {record['update']} ({record['steps']} steps); "
          f"changed: {changed} (recorded in its config.json, forked_from)", file=sys.stderr)
    return run


def _resume_changes(args: argparse.Namespace) -> dict:
    """--resume continues a run with its own config: the resumable fields given apply (a
    larger --total-steps, --ray, --workers, ...); a flag that would change the run is an
    error, not silently dropped."""
    given = given_settings(args, TrainConfig)
    refused = [typed_flag(args, name) for name in given if name not in RESUMABLE]
    refused += [flag for dest, flag in (("config", "--config"), ("run_dir", "--run-dir")) if getattr(args, dest)]
    if refused:
        raise ConfigError(f"--resume continues {args.resume} with the config it was started with; "
                          f"{', '.join(refused)} cannot change it (only {RESUME_FLAGS} apply). "
                          "Start a new run (--run-dir) to train with other settings")
    return {name: value for name, value in given.items() if name in RESUMABLE}


class _StopRequest:
    """SIGUSR1: finish the updates up to the next checkpoint, then stop (exit 0) with
    nothing lost, where SIGINT/SIGTERM lose the updates since the last one. Installed
    before anything slow starts (imports, loading a checkpoint, Ray), so that an early
    signal is kept, not fatal; the handler only sets flags (no I/O inside a handler)."""

    def __init__(self):
        self.requested = False
        self.trainer = None
        signal.signal(signal.SIGUSR1, self._handler)

    def _handler(self, signum, frame) -> None:
        self.requested = True
        if self.trainer is not None:
            self.trainer.stop_at_checkpoint = True

    def attach(self, trainer) -> None:
        self.trainer = trainer
        trainer.stop_at_checkpoint = self.requested


def _train(args: argparse.Namespace) -> int:
    # The local Trainer, or with --ray (or 'ray' in the config) the distributed one.
    stop = _StopRequest()
    apply_defaults(args, TrainCommand)
    from ..rl.distributed import make_trainer
    trainer = None
    try:
        if args.fork_from:
            trainer = make_trainer(None, _fork(args), resume=True, quiet=args.quiet)
            print(f"cpgwalk train: the fork goes on from update {trainer.updates_done} "
                  f"({trainer.steps_done} of {trainer.config.total_steps} steps)", file=sys.stderr)
        elif args.resume:
            trainer = make_trainer(None, Path(args.resume), resume=True, quiet=args.quiet,
                                   changes=_resume_changes(args), switch_physics_to=args.switch_physics)
            print(f"cpgwalk train: resuming {trainer.run_dir} at update {trainer.updates_done} "
                  f"({trainer.steps_done} of {trainer.config.total_steps} steps)", file=sys.stderr)
            if args.switch_physics:
                print(f"cpgwalk train: from update {trainer.updates_done} on the run trains under physics "
                      f"{args.switch_physics} (recorded in its config.json, physics_switches)", file=sys.stderr)
        else:
            cfg = _config_from_args(args)
            run = Path(args.run_dir) if args.run_dir else Path("runs") / f"{cfg.scenario_label}-{cfg.algorithm}-s{cfg.seed}"
            check_distinct({"--run-dir (its config.json)": run / "config.json"}, {"--config": args.config})
            # The trainer refuses --switch-physics here: a fresh run starts under its preset.
            trainer = make_trainer(cfg, check_output_dir(run, "--run-dir"), quiet=args.quiet,
                                   switch_physics_to=args.switch_physics)
        stop.attach(trainer)
        row = trainer.run()
        if trainer.updates_done < trainer.n_updates:
            print(f"cpgwalk train: stopped at the checkpoint of update {trainer.updates_done} "
                  f"({trainer.steps_done} of {trainer.config.total_steps} steps), as SIGUSR1 asked: "
                  f"`cpgwalk train --resume {trainer.run_dir}` continues exactly from it", file=sys.stderr)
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
               "updates": trainer.updates_done, "finished": trainer.updates_done >= trainer.n_updates,
               "wall_s": round(trainer.wall_s, 1),
               "best_reward_per_episode": trainer.best_reward,
               "last": {k: row.get(k) for k in ("reward_per_episode", "episode_s", "samples_per_s")}}
    if hasattr(trainer, "transfer_summary"):
        summary["distributed"] = trainer.transfer_summary()
    print(json.dumps(summary, indent=2))
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from ..rl.sweep import run_sweep
    from ..rl.sweep_grid import grid
    apply_defaults(args, SweepSettings)
    axes = grid(args.set)  # before the folder is made: a bad --set writes nothing
    result = run_sweep(out_dir=check_output_dir(args.out_dir, "--out-dir"), algorithms=args.algorithm,
                       steps_per_env=args.steps_per_env, seeds=args.seed, total_steps=args.total_steps,
                       scenario=args.scenario, num_envs=args.num_envs, parallel=args.parallel, ray_address=args.ray,
                       weight_msl=args.weight_msl, weight_psl=args.weight_psl, axes=axes)
    print(json.dumps(result, indent=2))
    return 0


def _export(args: argparse.Namespace) -> int:
    from ..rl.export import export_mlp_text
    apply_defaults(args, ExportCommand)
    src = named_policy_file(args.policy)
    if src is None:
        raise ConfigError("export-policy: 'baseline' is the walk engine alone, with no network to export; "
                          f"give a shipped policy ({', '.join(SHIPPED_POLICIES)}) or a policy .pt file")
    check_distinct({"--out": args.out}, {"policy": src})
    out = export_mlp_text(src, check_output_file(args.out, "--out"))
    print(json.dumps({"policy": str(src), "exported": str(out)}))
    return 0


def add_commands(sub) -> None:
    x = sub.add_parser("export-policy", help="write a policy as plain text for the C++ binary (cpgwalk-gait --policy)")
    x.add_argument("policy", help=f"a shipped policy ({', '.join(SHIPPED_POLICIES)}) or a policy .pt file")
    add_settings_flags(x, ExportCommand)
    x.set_defaults(func=_export)

    t = sub.add_parser("train", help="train a residual policy with PPO, PPO+MSL or PPO+PSL")
    add_settings_flags(t, TrainCommand)
    add_settings_flags(t, TrainConfig)
    t.set_defaults(func=_train)


def add_sweep(sub) -> None:
    s = sub.add_parser("sweep", help="PPO vs PPO+MSL vs PPO+PSL over batch sizes and seeds (the evolution figure), "
                       "and any training setting (--set)")
    add_settings_flags(s, SweepSettings)
    s.set_defaults(func=_sweep)
