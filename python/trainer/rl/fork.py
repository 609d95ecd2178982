"""A fork: a new run that starts from another run's checkpoint with some settings changed.

The new run folder gets the checkpoint's whole state (networks, normalizer, optimizer,
RNG, update and step counters, recent episodes) under the new config, and the source's
progress rows up to the checkpoint (the rows after it are dropped when the fork runs, as
on a resume), so its curves start where the source's were; then it
is resumed like any run. A fork that changes nothing continues the source exactly (tested):
a branch of a run, for trying another setting from a point of it (another learning-rate
schedule, a mixed batch of scenarios) while the source goes on. The fork records in its
config (`forked_from`) the checkpoint it came from (path, sha256, update, steps) and every
setting it changed, old and new, since its results depend on both stretches.
"""
from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

from . import checkpoint as ckpt
from .config import RESUMABLE, ConfigError, TrainConfig
from .trainer import CONFIG_JSON, PROGRESS_CSV
from ..files import claim_run_folder, write_atomic

# Not settings of the branch but of its history: the fork carries them over as they were.
CARRIED = ("physics_switches", "forked_from")


def source_checkpoint(source: Path) -> Path:
    """A run folder's checkpoint, or a checkpoint file itself."""
    source = Path(source)
    path = source / ckpt.CHECKPOINT if source.is_dir() else source
    if not path.is_file():
        raise ConfigError(f"--fork-from {source}: no checkpoint there (a run folder with {ckpt.CHECKPOINT}, "
                          "or a checkpoint file)")
    return path


def base_config(path: Path) -> tuple[dict, TrainConfig]:
    """The checkpoint's state and the config it was saved under (the fork's base)."""
    try:
        state = ckpt.load(path)
    except (ValueError, FileNotFoundError) as e:
        raise ConfigError(f"--fork-from: {e}") from None
    try:
        config = TrainConfig.from_dict(state["config"])
    except ConfigError as e:
        raise ConfigError(f"--fork-from {path}: its config is not this version's ({e})") from None
    return state, config


def fork_run(path: Path, state: dict, base: TrainConfig, config: TrainConfig, run_dir: Path) -> dict:
    """Write the fork's run folder (config.json, checkpoint.pt, progress.csv) from the
    source checkpoint `path` (its loaded `state` and config `base`) under `config`; the
    record of the fork is returned (and in config.forked_from)."""
    run_dir = Path(run_dir)
    if (run_dir / ckpt.CHECKPOINT).exists() or (run_dir / CONFIG_JSON).exists():
        raise ConfigError(f"--run-dir {run_dir}: already holds a run; a fork starts a new one")
    steps = int(state["steps_done"])
    if config.total_steps <= steps:
        raise ConfigError(f"--total-steps {config.total_steps}: the checkpoint forked from has already taken "
                          f"{steps} steps; give the fork more", field="total_steps")
    old, new = json.loads(base.to_json()), json.loads(config.to_json())
    # The resumable settings (budget, threads, Ray) change nothing in the results: not recorded.
    changed = {k: [old.get(k), v] for k, v in sorted(new.items())
               if k not in CARRIED and k not in RESUMABLE and old.get(k) != v}
    shape = [k for k in ("hidden", "activation") if k in changed]
    if shape:
        raise ConfigError(f"--fork-from: {', '.join(shape)} cannot change in a fork (the checkpoint's networks "
                          f"have the source's layers); start a new run instead", field=shape[0])
    record = {"checkpoint": str(path), "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
              "update": int(state["updates_done"]), "steps": steps, "changed": changed}
    config.physics_switches = list(base.physics_switches)
    config.forked_from = [*base.forked_from, record]
    config.validate()
    agent = dict(state["agent"])
    if "learning_rate" in changed or "lr_schedule" in changed:
        # The branch starts at its own learning rate (else it keeps the source's, which a
        # KL-adaptive or linear schedule has moved).
        agent["learning_rate"] = config.learning_rate
        optimizer = agent.get("optimizer")
        if isinstance(optimizer, dict):
            agent["optimizer"] = {**optimizer, "param_groups": [{**g, "lr": config.learning_rate}
                                                                for g in optimizer.get("param_groups", [])]}
    lock = claim_run_folder(run_dir, new=True)  # refuses a folder no run made, or one in use
    ckpt.save_atomic({**state, "agent": agent, "config": json.loads(config.to_json())}, run_dir / ckpt.CHECKPOINT)
    source_log = path.parent / PROGRESS_CSV
    if source_log.is_file():
        # Whole: the rows after the checkpoint are dropped when the fork runs, as on any resume.
        shutil.copyfile(source_log, run_dir / PROGRESS_CSV)
    write_atomic(run_dir / CONFIG_JSON, config.to_json())
    lock.release()  # the trainer that resumes the fork takes it again
    return record
