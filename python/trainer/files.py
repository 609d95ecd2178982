"""Output files: checks of output paths, made before any work (a result that cannot be
written should fail in a second, not after an evaluation or an episode has run; nothing is
created), and atomic writes (a file is written beside its destination, then renamed onto
it, so an interruption, kill -9 included, leaves the previous file intact)."""
from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path
from typing import IO, Iterator, Union


def _exclusive_temp(path: Path) -> tuple[int, Path]:
    """A new, empty file beside `path`, created exclusively under an unpredictable name:
    O_CREAT|O_EXCL never opens what is already there (a file, or a symlink planted to
    redirect the write), O_NOFOLLOW refuses a link; mode 0666 less the umask, as for any
    file the user's programs create. In `path`'s folder, so that the rename is atomic."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(8)}.tmp")
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(f"{path}: could not create a temporary file beside it")


@contextlib.contextmanager
def atomic_open(path: Union[str, os.PathLike], mode: str = "wb", **open_kwargs) -> Iterator[IO]:
    """A file to write that replaces `path` only once it is complete and on disk. A write
    that fails (disk full, permission) raises OSError naming `path`."""
    path = Path(path)
    try:
        fd, tmp = _exclusive_temp(path)
    except OSError as e:
        raise OSError(e.errno, f"cannot write {path}: {e.strerror or e}") from None
    try:
        try:
            with os.fdopen(fd, mode, **open_kwargs) as fh:
                yield fh
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, path)
        except OSError as e:
            if e.filename is None and e.errno is not None:
                raise OSError(e.errno, f"writing {path} failed: {e.strerror or e}") from None
            raise
    finally:
        if os.path.lexists(tmp):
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
    if path.is_file():
        # cpgwalk's own data are never overwritten by another command's output.
        run = _run_folder(path)
        if run is not None and path.name in RUN_RECORDS:
            raise ValueError(f"{flag} {path}: is a file of the training run in {run} (cpgwalk train writes it); "
                             "give a file outside the run folder")
        with open(path, "rb") as fh:
            if fh.read(4) == _TORCH_MAGIC:
                raise ValueError(f"{flag} {path}: is a torch file (a policy or checkpoint), which {flag} would "
                                 "overwrite; give another file")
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


# The file `cpgwalk train` keeps in every run folder it writes: the run's lock
# (`RunLock`) and its mark (a folder without it, holding other files, is not a run's).
RUN_LOCK = "cpgwalk-run.lock"
_TORCH_MAGIC = b"PK\x03\x04"  # torch.save writes a zip archive
# The text files `cpgwalk train` keeps in a run folder (its .pt files are torch files); no
# other command's output may replace them (test_trust checks the trainer's names are here).
RUN_RECORDS = ("config.json", "progress.csv", "workers.log", "distributed.csv", "curriculum.csv")


def same_file(a: Union[str, os.PathLike], b: Union[str, os.PathLike]) -> bool:
    """`a` and `b` name one file: the same inode if both exist (links, `..`, symlinks), else
    the same resolved path."""
    a, b = Path(a), Path(b)
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
        return a.resolve() == b.resolve()
    except OSError:
        return False


def check_distinct(outputs: dict, inputs: dict) -> None:
    """Before any work: no output of a command is one of its inputs or another of its
    outputs (`export-policy p.pt --out p.pt` would destroy the policy). `outputs` and
    `inputs` map a flag to a path, a list of paths or None; ValueError naming both flags."""
    def items(d: dict):
        for flag, value in d.items():
            for v in (value if isinstance(value, (list, tuple)) else [value]):
                if v is not None and str(v) != "":
                    yield flag, Path(v)
    outs, ins = list(items(outputs)), list(items(inputs))
    for i, (oflag, out) in enumerate(outs):
        for iflag, inp in ins:
            if same_file(out, inp):
                raise ValueError(f"{oflag} {out}: is the input {iflag} {inp}; writing it would destroy it "
                                 "(give another output file)")
        for oflag2, out2 in outs[i + 1:]:
            if same_file(out, out2):
                raise ValueError(f"{oflag} {out} and {oflag2} {out2}: the same file for two outputs")


def _run_folder(path: Path) -> Path | None:
    """The training run folder `path` is in (its folder holds a run's lock or checkpoint)."""
    parent = path.parent
    if (parent / RUN_LOCK).exists() or (parent / "checkpoint.pt").is_file():
        return parent
    return None


class FileBusy(ValueError):
    """Another process is writing this run folder or results file."""


def _lock_holder(path: Path) -> str:
    """The pid holding a POSIX lock on `path`, from /proc/locks (Linux), else ''."""
    try:
        st = path.stat()
        want = f"{os.major(st.st_dev):02x}:{os.minor(st.st_dev):02x}:{st.st_ino}"
        with open("/proc/locks") as fh:
            for line in fh:
                parts = line.split()
                if "->" in parts:
                    continue  # a waiter, not the holder
                if len(parts) >= 6 and parts[1] in ("POSIX", "FLOCK") and parts[5].lower() == want.lower():
                    return f"pid {parts[4]}"
    except (OSError, ValueError):
        pass
    return ""


class WriterLock:
    """An exclusive lock held while this process writes a run folder (`path` its RUN_LOCK
    file) or a results file (`path` the file itself); a second process is refused at once,
    naming the holder's pid. Either lock ends with its process, kill -9 included (nothing
    stale is left to clean up). A run folder's is a POSIX lock (fcntl.lockf), which belongs
    to the process, so one process may take it twice (a test's trainer, then its resume);
    a results file's is a flock, which belongs to the open file and so survives the file's
    other opens and closes in this process (each append), where a POSIX lock would not.
    `what` names the thing for the message."""

    def __init__(self, path: Union[str, os.PathLike], what: str, per_process: bool = True):
        import fcntl
        self.path = Path(path)
        self.fh = open(self.path, "a")  # never truncates: a results file is locked as it is
        try:
            if per_process:
                fcntl.lockf(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            else:
                fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            holder = _lock_holder(self.path) or "pid unknown"
            self.fh.close()
            raise FileBusy(f"{what}: in use by another cpgwalk process ({holder}); wait for it to end, or "
                           "stop it first") from None

    def release(self) -> None:
        if not self.fh.closed:
            self.fh.close()


def claim_run_folder(run_dir: Union[str, os.PathLike], new: bool) -> WriterLock:
    """The lock of a run folder for `cpgwalk train`, before anything is written to it. A new
    run goes into a new or empty folder, or into one a cpgwalk run made (it has RUN_LOCK: a
    run stopped before its first checkpoint starts again); a folder holding other files
    (someone's own config.json or progress.csv) is refused, not overwritten."""
    run_dir = Path(run_dir)
    if new:
        if run_dir.exists() and not run_dir.is_dir():
            raise ValueError(f"--run-dir {run_dir}: is a file, not a directory")
        if run_dir.is_dir() and not (run_dir / RUN_LOCK).exists():
            others = sorted(p.name for p in run_dir.iterdir())
            if others:
                shown = ", ".join(others[:5]) + (", ..." if len(others) > 5 else "")
                raise ValueError(f"--run-dir {run_dir}: holds files no cpgwalk run made ({shown}); a new run "
                                 "goes into a new or empty folder")
        run_dir.mkdir(parents=True, exist_ok=True)
    return WriterLock(run_dir / RUN_LOCK, f"run folder {run_dir}")
