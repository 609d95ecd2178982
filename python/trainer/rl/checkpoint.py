"""Checkpoints: saved atomically (an interruption, kill -9 included, leaves the previous
checkpoint intact), the RNG states, and reading torch files with errors that name them."""
from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import torch

from ..files import atomic_open

CHECKPOINT = "checkpoint.pt"


def rng_state(generator: torch.Generator) -> dict:
    return {"torch": torch.get_rng_state(), "generator": generator.get_state(),
            "numpy": np.random.get_state(), "python": random.getstate()}


def restore_rng(state: dict, generator: torch.Generator) -> None:
    torch.set_rng_state(state["torch"])
    generator.set_state(state["generator"])
    np.random.set_state(state["numpy"])
    random.setstate(state["python"])


def save_atomic(obj: dict, path: Path) -> None:
    """torch.save, atomically (files.atomic_open)."""
    with atomic_open(path) as fh:
        torch.save(obj, fh)


def read_torch_file(path: Path, what: str, required: tuple[str, ...]) -> dict:
    """A dict saved by torch.save holding the `required` keys, or ValueError naming the
    file and what is wrong with it (empty, truncated, not a torch file, other content)."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path}: is a directory, not a {what}")
    if path.stat().st_size == 0:
        raise ValueError(f"{path}: empty file, not a {what}")
    try:
        d = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as e:  # whatever the bytes were, torch's own error is not the message
        reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ValueError(f"{path}: not a readable {what} (truncated, or not written by cpgwalk: "
                         f"{type(e).__name__}: {reason})") from None
    missing = [k for k in required if not isinstance(d, dict) or k not in d]
    if missing:
        raise ValueError(f"{path}: not a {what} (missing {', '.join(missing)})")
    return d


def load(path: Path) -> dict:
    path = Path(path)
    if not path.is_file() and not path.is_dir():
        raise FileNotFoundError(f"{path}: no checkpoint here")
    return read_torch_file(path, "cpgwalk checkpoint", ("agent", "rng", "updates_done", "steps_done", "config"))
