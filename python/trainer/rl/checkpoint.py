"""Checkpoints and policy files: saved atomically (an interruption, kill -9 included, leaves
the previous file intact) with a checksum of their content, the RNG states, and reading
torch files safely, with errors that name them.

Safe reading: a .pt file is a pickle, and unpickling may call any function the file names.
Policies are files people download and share, so every torch file cpgwalk reads is loaded
with `weights_only=True` (tensors, containers, numbers and strings only). The only other
objects allowed are the three numpy globals that rebuild a plain array (`_reconstruct`,
`ndarray`, `dtype` and the dtype classes): checkpoints written before this format held
numpy's RNG state as an array, and they must still resume bit for bit. None of these runs
code or touches a file. New checkpoints store that state as a tensor and numbers.

Checksum: `save_atomic` adds the sha256 of the content (`content_digest`: every key,
tensor dtype, shape and byte, number and string) under CHECKSUM_KEY; `read_torch_file`
recomputes it and refuses a file whose content changed. Files written before the checksum
(without the key) still load.
"""
from __future__ import annotations

import hashlib
import pickle
import random
import struct
from pathlib import Path

import numpy as np
import torch

from ..files import atomic_open

CHECKPOINT = "checkpoint.pt"
CHECKSUM_KEY = "content_sha256"


def rng_state(generator: torch.Generator) -> dict:
    """The RNG states as tensors, numbers and tuples of ints (loadable with weights_only)."""
    kind, keys, pos, has_gauss, cached_gaussian = np.random.get_state()
    numpy_state = {"kind": str(kind), "keys": torch.from_numpy(np.asarray(keys, dtype=np.int64)),
                   "pos": int(pos), "has_gauss": int(has_gauss), "cached_gaussian": float(cached_gaussian)}
    return {"torch": torch.get_rng_state(), "generator": generator.get_state(),
            "numpy": numpy_state, "python": random.getstate()}


def _numpy_state(state) -> tuple:
    """numpy's get_state() tuple from a checkpoint: the dict of this format, or the tuple
    (with its key array) of checkpoints written before it."""
    if isinstance(state, dict):
        keys = state["keys"]
        keys = keys.numpy() if isinstance(keys, torch.Tensor) else np.asarray(keys)
        return (state["kind"], keys.astype(np.uint32), int(state["pos"]), int(state["has_gauss"]),
                float(state["cached_gaussian"]))
    return tuple(state)


def restore_rng(state: dict, generator: torch.Generator) -> None:
    torch.set_rng_state(state["torch"])
    generator.set_state(state["generator"])
    np.random.set_state(_numpy_state(state["numpy"]))
    python = state["python"]
    random.setstate((python[0], tuple(python[1]), python[2]))


def _feed(h, x) -> None:
    """One value into the digest, tagged with its type (so 1, 1.0, '1' and [1] differ)."""
    if isinstance(x, torch.Tensor):
        t = x.detach().cpu().contiguous()
        h.update(b"T" + f"{t.dtype}{tuple(t.shape)}".encode())
        h.update(t.reshape(-1).view(torch.uint8).numpy().tobytes())
    elif isinstance(x, np.ndarray):
        a = np.ascontiguousarray(x)
        h.update(b"A" + f"{a.dtype.str}{a.shape}".encode() + a.tobytes())
    elif isinstance(x, dict):
        h.update(b"D%d:" % len(x))
        for k in sorted(x, key=lambda k: (type(k).__name__, repr(k))):
            _feed(h, k)
            _feed(h, x[k])
    elif isinstance(x, (list, tuple)):
        h.update((b"L%d:" if isinstance(x, list) else b"U%d:") % len(x))
        for v in x:
            _feed(h, v)
    elif isinstance(x, (bool, np.bool_)):
        h.update(b"?1" if x else b"?0")
    elif isinstance(x, (int, np.integer)):
        h.update(b"I" + str(int(x)).encode() + b";")
    elif isinstance(x, (float, np.floating)):
        h.update(b"F" + struct.pack("<d", float(x)))
    elif isinstance(x, str):
        b = x.encode()
        h.update(b"S%d:" % len(b) + b)
    elif isinstance(x, bytes):
        h.update(b"B%d:" % len(x) + x)
    elif x is None:
        h.update(b"N")
    else:
        raise TypeError(f"cannot checksum a {type(x).__name__}")


def content_digest(obj: dict) -> str:
    """sha256 of a file's content, without its own checksum entry."""
    h = hashlib.sha256()
    _feed(h, {k: v for k, v in obj.items() if k != CHECKSUM_KEY})
    return h.hexdigest()


def save_atomic(obj: dict, path: Path) -> None:
    """torch.save, atomically (files.atomic_open), with the content's checksum."""
    obj = {**obj, CHECKSUM_KEY: content_digest(obj)}
    with atomic_open(path) as fh:
        torch.save(obj, fh)


def _numpy_array_globals() -> list:
    """Exactly what unpickling a plain numpy array needs (old checkpoints' RNG state), under
    the names numpy 1 and numpy 2 write: the array rebuilder, the array and dtype types."""
    core = getattr(np, "_core", None) or np.core
    reconstruct = core.multiarray._reconstruct
    allowed = [reconstruct, (reconstruct, "numpy.core.multiarray._reconstruct"),
               (reconstruct, "numpy._core.multiarray._reconstruct"), np.ndarray, np.dtype]
    dtypes = getattr(np, "dtypes", None)
    if dtypes is not None:  # numpy >= 1.25 pickles a dtype as its class
        allowed += [getattr(dtypes, n) for n in dir(dtypes) if n.endswith("DType") and isinstance(getattr(dtypes, n), type)]
    return allowed


def read_torch_file(path: Path, what: str, required: tuple[str, ...]) -> dict:
    """A dict saved by torch.save holding the `required` keys, or ValueError naming the
    file and what is wrong with it (empty, truncated, not a torch file, a file that would
    run code when loaded, content that does not match its checksum, other content)."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{path}: is a directory, not a {what}")
    if path.stat().st_size == 0:
        raise ValueError(f"{path}: empty file, not a {what}")
    try:
        with torch.serialization.safe_globals(_numpy_array_globals()):
            d = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError as e:
        # torch names the global the file asked for ("Unsupported global: GLOBAL posix.system").
        if "GLOBAL" in str(e) or "global" in str(e).split("WeightsUnpickler error:")[-1]:
            detail = next((line.strip() for line in str(e).splitlines() if "GLOBAL" in line or "global" in line),
                          str(e).strip().splitlines()[0] if str(e).strip() else "")
            raise ValueError(f"{path}: refused: not a {what}; loading it would call code the file names, which "
                             f"cpgwalk never does (it reads only tensors, numbers and strings from .pt files): "
                             f"{detail}") from None
        raise ValueError(f"{path}: not a readable {what} (truncated, or not written by cpgwalk: "
                         f"UnpicklingError: {str(e).strip().splitlines()[0] if str(e).strip() else ''})") from None
    except Exception as e:  # whatever the bytes were, torch's own error is not the message
        reason = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ValueError(f"{path}: not a readable {what} (truncated, or not written by cpgwalk: "
                         f"{type(e).__name__}: {reason})") from None
    if isinstance(d, dict) and CHECKSUM_KEY in d:
        try:
            ok = d[CHECKSUM_KEY] == content_digest(d)
        except TypeError as e:
            raise ValueError(f"{path}: not a {what} ({e})") from None
        if not ok:
            raise ValueError(f"{path}: corrupt {what}: its content does not match the checksum it was written "
                             "with (the file changed on disk); use a backup or an earlier checkpoint")
    missing = [k for k in required if not isinstance(d, dict) or k not in d]
    if missing:
        raise ValueError(f"{path}: not a {what} (missing {', '.join(missing)})")
    return d


def load(path: Path) -> dict:
    path = Path(path)
    if not path.is_file() and not path.is_dir():
        raise FileNotFoundError(f"{path}: no checkpoint here")
    return read_torch_file(path, "cpgwalk checkpoint", ("agent", "rng", "updates_done", "steps_done", "config"))
