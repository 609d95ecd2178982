"""Output files: checks of output paths, made before any work (a result that cannot be
written should fail in a second, not after an evaluation or an episode has run; nothing is
created), and atomic writes (a file is written beside its destination, then renamed onto
it, so an interruption, kill -9 included, leaves the previous file intact)."""
from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import IO, Iterator, Union


@contextlib.contextmanager
def atomic_open(path: Union[str, os.PathLike], mode: str = "wb", **open_kwargs) -> Iterator[IO]:
    """A file to write that replaces `path` only once it is complete and on disk."""
    path = Path(path)
    tmp = path.with_name(path.name + f".tmp{os.getpid()}")
    try:
        with open(tmp, mode, **open_kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_atomic(path: Union[str, os.PathLike], data: Union[str, bytes]) -> Path:
    """Writes text or bytes to `path` atomically (see `atomic_open`)."""
    with atomic_open(path, "wb") as fh:
        fh.write(data.encode() if isinstance(data, str) else data)
    return Path(path)


def _writable_parent(path: Path, flag: str) -> None:
    """The first existing ancestor of `path` must be a directory this process can write."""
    parent = path.parent
    while not parent.exists():
        if parent == parent.parent:
            break
        parent = parent.parent
    if not parent.is_dir():
        raise ValueError(f"{flag} {path}: {parent} is a file, not a directory")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise ValueError(f"{flag} {path}: cannot write in {parent} (permission denied)")


def check_output_file(path: str | os.PathLike, flag: str) -> Path:
    """`path` can be written as a file: not a directory, writable if it exists, and its
    folder exists or can be made. ValueError naming the flag and the path otherwise."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{flag} {path}: is a directory; give a file name")
    if path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"{flag} {path}: the file exists and is not writable")
    _writable_parent(path, flag)
    return path


def check_output_dir(path: str | os.PathLike, flag: str) -> Path:
    """`path` can hold output files: a writable directory, or one that can be made."""
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise ValueError(f"{flag} {path}: is a file, not a directory")
        if not os.access(path, os.W_OK | os.X_OK):
            raise ValueError(f"{flag} {path}: cannot write in this directory (permission denied)")
        return path
    _writable_parent(path, flag)
    return path
