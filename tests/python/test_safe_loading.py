"""Issue 28, safe loading: a crafted policy or checkpoint runs nothing and creates nothing;
every committed policy and checkpoint loads exactly as with the unrestricted loader (old
checkpoints hold numpy's RNG state as an array) and its RNG continues bit for bit; the
new format (RNG state as tensors and numbers) too; a checksum refuses a checkpoint whose
content changed (two flipped bytes), naming it."""
import pickle
import random
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from cpgwalk import cli  # noqa: E402
from cpgwalk.paths import SHIPPED_POLICIES  # noqa: E402
from cpgwalk.rl import checkpoint as ckpt  # noqa: E402
from cpgwalk.rl.config import TrainConfig  # noqa: E402
from cpgwalk.rl.policy_file import FORMAT, LoadedPolicy  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
COMMITTED_PT = (sorted(p for p in (REPO / "docs" / "results").rglob("*.pt"))
                + [p.path for p in SHIPPED_POLICIES.values()])
TINY = dict(scenario="a", total_steps=4 * 2 * 64, num_envs=2, num_threads=1, steps_per_env=64, epochs=1,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=5)


def equal(a, b) -> bool:
    """Deep equality of loaded torch files (tensors, arrays, containers, numbers)."""
    if isinstance(a, torch.Tensor):
        return isinstance(b, torch.Tensor) and a.dtype == b.dtype and torch.equal(a, b)
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(equal(x, y) for x, y in zip(a, b))
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a):
        return np.isnan(b)
    return type(a) is type(b) and a == b


class _CreatesAFile:
    """Unpickling this calls open(path, 'w'): the file appears if the loader runs code."""

    def __init__(self, path: Path):
        self.path = str(path)

    def __reduce__(self):
        return (open, (self.path, "w"))


def test_a_crafted_policy_or_checkpoint_runs_nothing_and_is_refused(tmp_path):
    marker = tmp_path / "pwned"
    evil = tmp_path / "evil.pt"
    torch.save({"format": FORMAT, "payload": _CreatesAFile(marker)}, evil)
    raw = tmp_path / "evil_raw.pt"  # a plain pickle (torch's legacy format), not a zip
    raw.write_bytes(pickle.dumps({"agent": _CreatesAFile(marker)}, protocol=2))
    for path in (evil, raw):
        with pytest.raises(ValueError, match=rf"{path.name}: refused: .*would call code"):
            LoadedPolicy(path)
        with pytest.raises(ValueError, match=rf"{path.name}: refused"):
            ckpt.load(path)
    # Through the commands that read policies and checkpoints.
    out = tmp_path / "out.txt"
    assert cli.main(["export-policy", str(evil), "--out", str(out)]) == 2
    assert cli.main(["play", "--policy", str(evil), "--seconds", "1"]) == 2
    assert cli.main(["train", "--fork-from", str(evil), "--run-dir", str(tmp_path / "fork")]) == 2
    assert not marker.exists() and not out.exists() and not (tmp_path / "fork").exists()


def test_every_committed_policy_and_checkpoint_loads_as_before():
    """weights_only loading (and the numpy allowlist of old checkpoints) gives exactly what
    the unrestricted loader gave, for every .pt file in the repository."""
    assert len(COMMITTED_PT) > 20
    checkpoints = 0
    for path in COMMITTED_PT:
        old = torch.load(path, map_location="cpu", weights_only=False)
        if path.name == ckpt.CHECKPOINT:
            new = ckpt.load(path)
            checkpoints += 1
        else:
            new = ckpt.read_torch_file(path, "cpgwalk policy file", ("format",))
            LoadedPolicy(path)
        assert equal(old, new), path
    assert checkpoints >= 4  # the long runs' (old format: numpy RNG state as an array)


def _draws(generator: torch.Generator) -> list:
    return [np.random.random(3).tolist(), random.random(), torch.rand(2).tolist(),
            torch.rand(2, generator=generator).tolist(), np.random.normal()]


def test_an_old_checkpoints_rng_state_continues_exactly_and_so_does_the_new_format(tmp_path):
    path = REPO / "docs" / "results" / "long_run" / "b_psl_kl_g999" / ckpt.CHECKPOINT
    old = torch.load(path, map_location="cpu", weights_only=False)["rng"]
    new = ckpt.load(path)["rng"]
    g = torch.Generator()
    ckpt.restore_rng(old, g)
    expected = _draws(g)
    ckpt.restore_rng(new, g)
    assert _draws(g) == expected
    # Re-saved in this format (tensors and numbers only), it continues exactly too.
    np.random.normal()  # a cached gaussian in numpy's state
    state = ckpt.rng_state(g)
    expected = _draws(g)
    ckpt.save_atomic({"rng": state}, tmp_path / "rng.pt")
    assert ckpt.CHECKSUM_KEY in torch.load(tmp_path / "rng.pt", weights_only=True)  # plain data
    ckpt.restore_rng(ckpt.read_torch_file(tmp_path / "rng.pt", "test file", ("rng",))["rng"], g)
    assert _draws(g) == expected


def _flip_two_bytes_in(path: Path, record_suffix: str) -> None:
    """Flips two bytes in the middle of the stored (uncompressed) zip record `…record_suffix`."""
    with zipfile.ZipFile(path) as z:
        info = next(i for i in z.infolist() if i.filename.endswith(record_suffix))
    data = bytearray(path.read_bytes())
    # Local header: 30 bytes + name + extra, then the data.
    name_len = int.from_bytes(data[info.header_offset + 26: info.header_offset + 28], "little")
    extra_len = int.from_bytes(data[info.header_offset + 28: info.header_offset + 30], "little")
    start = info.header_offset + 30 + name_len + extra_len
    mid = start + info.file_size // 2
    data[mid] ^= 0x10
    data[mid + 1] ^= 0x01
    path.write_bytes(bytes(data))


def test_a_checkpoint_with_two_flipped_bytes_is_refused_naming_it(tmp_path):
    run = tmp_path / "run"
    Trainer(TrainConfig(**TINY), run, quiet=True).run()
    state = ckpt.load(run / ckpt.CHECKPOINT)  # the new format carries a checksum, which holds
    assert state[ckpt.CHECKSUM_KEY] == ckpt.content_digest(state)
    bad = tmp_path / "flipped" / ckpt.CHECKPOINT
    bad.parent.mkdir()
    shutil.copy(run / ckpt.CHECKPOINT, bad)
    with zipfile.ZipFile(bad) as z:
        biggest = max((i for i in z.infolist() if "/data/" in i.filename), key=lambda i: i.file_size)
    _flip_two_bytes_in(bad, biggest.filename)
    torch.load(bad, weights_only=False)  # torch alone reads it without complaint
    with pytest.raises(ValueError, match=rf"{bad}: corrupt cpgwalk checkpoint: its content does not match"):
        ckpt.load(bad)
    # Resume and fork refuse it too, naming it.
    shutil.copy(run / "config.json", bad.parent / "config.json")
    with pytest.raises(ValueError, match="corrupt cpgwalk checkpoint"):
        Trainer(None, bad.parent, resume=True, quiet=True)
    assert cli.main(["train", "--fork-from", str(bad.parent), "--run-dir", str(tmp_path / "fork"),
                     "--total-steps", str(10 ** 6)]) == 2
    assert not (tmp_path / "fork").exists()


