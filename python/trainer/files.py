"""Checks of output paths, made before any work: a result that cannot be written should
fail in a second, not after an evaluation or an episode has run. Nothing is created."""
from __future__ import annotations

import os
from pathlib import Path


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
