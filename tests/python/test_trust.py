"""Issue 28: nothing runs that a file did not ask for, nothing is overwritten that the user
did not name (safe loading and checksums: test_safe_loading.py). A
local Ray cluster on 127.0.0.1 only, exclusive temp files, outputs never equal to inputs,
locked run folders and results files (two real processes), one env from two threads, and
bad data refused when read."""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import cpgwalk  # noqa: E402
from cpgwalk import cli, envs  # noqa: E402
from cpgwalk.files import atomic_open, write_atomic  # noqa: E402
from cpgwalk.paths import SHIPPED_POLICY  # noqa: E402
from cpgwalk.rl.config import TrainConfig  # noqa: E402
from cpgwalk.rl.policy_file import LoadedPolicy  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

TINY = dict(scenario="a", total_steps=4 * 2 * 64, num_envs=2, num_threads=1, steps_per_env=64, epochs=1,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=5)


def sha(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# ------------------------------------------------------------------ 2. Ray on the loopback only

_LISTENERS = r"""
import json, os, sys
import ray
from cpgwalk.rl.distributed import connect

def children(pid):
    out = []
    for p in os.listdir("/proc"):
        if p.isdigit():
            try:
                stat = open(f"/proc/{p}/stat").read()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.append(int(p))
    return out

def tree(pid):
    todo, seen = [pid], []
    while todo:
        p = todo.pop()
        seen.append(p)
        todo += children(p)
    return seen

def inodes(pid):
    found = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if link.startswith("socket:["):
                found.add(link[8:-1])
    except OSError:
        pass
    return found

assert connect(ray, "local")
import time; time.sleep(5)  # the agents start after init returns
ours = {}
for pid in tree(os.getpid()):
    for ino in inodes(pid):
        ours[ino] = pid
listeners = []
for table in ("/proc/net/tcp", "/proc/net/tcp6"):
    for line in open(table).read().splitlines()[1:]:
        f = line.split()
        if f[3] == "0A" and f[9] in ours:  # LISTEN
            name = open(f"/proc/{ours[f[9]]}/comm").read().strip()
            listeners.append([table, f[1], name])
ray.shutdown()
print(json.dumps(listeners))
"""


def test_a_local_ray_cluster_listens_on_127_0_0_1_only(ray_module, tmp_path):
    r = subprocess.run([sys.executable, "-c", _LISTENERS], capture_output=True, text=True, timeout=300,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-3000:]
    listeners = json.loads(r.stdout.strip().splitlines()[-1])
    names = {n for _, _, n in listeners}
    assert len(listeners) >= 2 and any("gcs" in n for n in names) and any("raylet" in n for n in names), listeners
    # 127.0.0.1; in tcp6 ::1 or the IPv4-mapped ::ffff:127.0.0.1.
    loopback = {"/proc/net/tcp": {"0100007F"},
                "/proc/net/tcp6": {"00000000000000000000000001000000", "0000000000000000FFFF00000100007F"}}
    outside = [(n, addr) for table, addr, n in listeners if addr.split(":")[0].upper() not in loopback[table]]
    assert not outside, f"Ray listeners not on 127.0.0.1: {outside}"


# ------------------------------------------------------------------ 3. exclusive temp files

def test_atomic_writes_never_follow_a_planted_symlink(tmp_path, monkeypatch):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "out.txt"
    old_name = out.with_name(out.name + f".tmp{os.getpid()}")  # the name the old code used
    old_name.symlink_to(victim)
    write_atomic(out, "new")
    assert out.read_text() == "new" and victim.read_text() == "precious" and old_name.is_symlink()
    # Even a link planted at the very name drawn is not followed: the next name is taken.
    import secrets
    names = iter(["planted", "fresh"])
    monkeypatch.setattr(secrets, "token_hex", lambda n: next(names))
    (tmp_path / f".{out.name}.planted.tmp").symlink_to(victim)
    with atomic_open(out, "w") as fh:
        fh.write("newer")
    assert out.read_text() == "newer" and victim.read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [".out.txt.planted.tmp", old_name.name, "out.txt", "victim.txt"])
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask


def _gait():
    import sysconfig
    exe = shutil.which("cpgwalk-gait") or shutil.which("cpgwalk-gait", path=sysconfig.get_path("scripts"))
    assert exe, "cpgwalk-gait not installed"
    return exe


def test_the_cpp_binary_never_follows_a_planted_symlink(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    summary = tmp_path / "summary.json"
    # The binary's pid is known in the child before exec: plant the old predictable name.
    plant = lambda: os.symlink(victim, f"{summary}.tmp.{os.getpid()}")  # noqa: E731
    r = subprocess.run([_gait(), "--seconds", "1.5", "--stand-seconds", "1", "--quiet", "--summary", str(summary)],
                       capture_output=True, text=True, timeout=300, preexec_fn=plant)
    assert r.returncode == 0, r.stderr
    assert victim.read_text() == "precious"
    assert json.loads(summary.read_text())["sim_seconds"] == pytest.approx(1.5)
    assert not summary.is_symlink()
    left = sorted(p.name for p in tmp_path.iterdir())
    assert len(left) == 3 and "summary.json" in left and "victim.txt" in left  # and the planted link


# ------------------------------------------------------------------ 4. outputs are never inputs

def test_an_output_that_is_an_input_is_refused_before_any_work(tmp_path, capsys):
    policy = tmp_path / "p.pt"
    shutil.copy(SHIPPED_POLICY, policy)
    digest = sha(policy)
    link = tmp_path / "hardlink.pt"
    os.link(policy, link)
    cases = [["export-policy", str(policy), "--out", str(policy)],
             ["export-policy", str(policy), "--out", str(link)],
             ["export-policy", "shipped", "--out", str(SHIPPED_POLICY)],
             ["evaluate", "--policy", str(policy), "--markdown", str(policy), "--episodes", "1"],
             ["evaluate", "--policy", "baseline", str(policy), "--results", str(tmp_path / ".." / tmp_path.name / "p.pt"),
              "--episodes", "1"],
             ["play", "--policy", str(policy), "--replay", str(policy), "--seconds", "1"]]
    for argv in cases:
        assert cli.main(argv) == 2, argv
        assert "is the input" in capsys.readouterr().err, argv
    assert sha(policy) == digest and sha(SHIPPED_POLICY) != "" and link.exists()
    md = tmp_path / "t.md"
    assert cli.main(["evaluate", "--policy", "baseline", "--markdown", str(md), "--results", str(md),
                     "--episodes", "1"]) == 2
    assert "the same file for two outputs" in capsys.readouterr().err and not md.exists()


def test_a_command_never_overwrites_a_runs_files_or_a_torch_file(tmp_path, capsys):
    run = tmp_path / "run"
    Trainer(TrainConfig(**TINY), run, quiet=True).run()
    before = {p.name: sha(p) for p in run.iterdir() if p.is_file()}
    assert cli.main(["evaluate", "--policy", "baseline", "--markdown", str(run / "policy.pt"),
                     "--episodes", "1"]) == 2
    assert "is a torch file" in capsys.readouterr().err
    for target, message in (("checkpoint.pt", "is a torch file"), ("config.json", "is a file of the training run"),
                            ("progress.csv", "is a file of the training run")):
        assert cli.main(["evaluate", "--policy", "baseline", "--markdown", str(run / target),
                         "--episodes", "1"]) == 2
        assert message in capsys.readouterr().err
    from cpgwalk import files
    from cpgwalk.rl import distributed, push_curriculum, trainer
    assert {trainer.CONFIG_JSON, trainer.PROGRESS_CSV, distributed.WORKERS_LOG,
            distributed.DISTRIBUTED_CSV, push_curriculum.CURRICULUM_CSV} <= set(files.RUN_RECORDS)
    # A file of the user's own in the run folder may be written again (an evaluation resumed).
    table = run / "table.md"
    assert cli.main(["evaluate", "--policy", "baseline", "--markdown", str(table), "--episodes", "1",
                     "--scenarios", "a", "--forces", "0", "--cap", "0.5", "--quiet"]) == 0
    assert cli.main(["evaluate", "--policy", "baseline", "--markdown", str(table), "--episodes", "1",
                     "--scenarios", "a", "--forces", "0", "--cap", "0.5", "--quiet"]) == 0
    capsys.readouterr()
    stray = tmp_path / "policy_copy.pt"
    shutil.copy(run / "policy.pt", stray)
    assert cli.main(["export-policy", "shipped", "--out", str(stray)]) == 2
    assert "is a torch file" in capsys.readouterr().err
    assert {p.name: sha(p) for p in run.iterdir() if p.is_file() and p.name != "table.md"} == before
    assert sha(stray) == sha(run / "policy.pt")


def test_train_refuses_a_folder_holding_files_no_run_made(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "config.json").write_text('{"my": "own"}')
    (mine / "progress.csv").write_text("my,own\n1,2\n")
    assert cli.main(["train", "--run-dir", str(mine), "--scenario", "a", "--total-steps", "256",
                     "--num-envs", "2", "--steps-per-env", "64", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"--run-dir {mine}: holds files no cpgwalk run made (config.json, progress.csv)" in err
    assert (mine / "config.json").read_text() == '{"my": "own"}'
    assert (mine / "progress.csv").read_text() == "my,own\n1,2\n"
    assert sorted(p.name for p in mine.iterdir()) == ["config.json", "progress.csv"]
    # --config inside the run folder it would overwrite.
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    (fresh / "config.json").write_text(TrainConfig(**TINY).to_json())
    assert cli.main(["train", "--config", str(fresh / "config.json"), "--run-dir", str(fresh)]) == 2


def test_the_cpp_binary_refuses_an_output_that_is_its_policy(tmp_path):
    from cpgwalk.rl.export import export_mlp_text
    text = export_mlp_text(SHIPPED_POLICY, tmp_path / "x.txt")
    digest = sha(text)
    schedule = tmp_path / "sched.txt"
    schedule.write_text("0 0.1 0 0\n")
    for argv, message in ((["--policy", str(text), "--summary", str(text)], f"--summary {text}: is the input --policy"),
                          (["--schedule", str(schedule), "--csv", str(schedule)],
                           f"--csv {schedule}: is the input --schedule")):
        r = subprocess.run([_gait(), *argv, "--seconds", "2", "--quiet"], capture_output=True, text=True, timeout=300)
        assert r.returncode == 2 and message in r.stderr, r.stderr
    assert schedule.read_text() == "0 0.1 0 0\n"
    r = subprocess.run([_gait(), "--summary", str(tmp_path / "s.json"), "--csv", str(tmp_path / "s.json"),
                        "--seconds", "2", "--quiet"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "the same file for two outputs" in r.stderr, r.stderr
    assert sha(text) == digest and not (tmp_path / "s.json").exists()


# ------------------------------------------------------------------ 5. locks (two real processes)

_HOLD = r"""
import sys
from pathlib import Path
{setup}
print("held", flush=True)
sys.stdin.readline()
"""


def _holder(code: str):
    p = subprocess.Popen([sys.executable, "-c", _HOLD.format(setup=code)], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "held"
    return p


def test_a_run_folder_is_locked_while_train_writes_it(tmp_path):
    run = tmp_path / "run"
    config = dict(TINY)
    holder = _holder(f"from cpgwalk.rl.config import TrainConfig\nfrom cpgwalk.rl.trainer import Trainer\n"
                     f"t = Trainer(TrainConfig(**{config!r}), Path({str(run)!r}), quiet=True)")
    try:
        for argv in (["--resume", str(run)], ["--run-dir", str(run), "--scenario", "a", "--num-envs", "2",
                                              "--steps-per-env", "64", "--total-steps", "256"]):
            r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", *argv, "--quiet"],
                               capture_output=True, text=True, timeout=120)
            assert r.returncode == 2, r.stderr
            assert f"run folder {run}: in use by another cpgwalk process (pid {holder.pid})" in r.stderr
        assert not (run / "progress.csv").exists()
    finally:
        holder.communicate("\n", timeout=60)
    # Once the holder is gone (its lock with it), the run resumes.
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--resume", str(run), "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr


def test_a_results_file_is_locked_while_evaluate_writes_it(tmp_path):
    results = tmp_path / "r.jsonl"
    holder = _holder("from cpgwalk.evaluation.results import ResultsFile\n"
                     "from cpgwalk.evaluation.settings import EvalSettings\n"
                     f"f = ResultsFile(Path({str(results)!r}), EvalSettings(episodes=1, scenarios=['a'], "
                     "forces=[0.0], cap_s=1.0).validate())")
    try:
        before = results.read_bytes()
        r = subprocess.run([sys.executable, "-m", "cpgwalk", "evaluate", "--policy", "baseline", "--episodes", "1",
                            "--scenarios", "a", "--forces", "0", "--cap", "1", "--results", str(results),
                            "--quiet"], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, r.stderr
        assert f"--results {results}: in use by another cpgwalk process (pid {holder.pid})" in r.stderr
        assert results.read_bytes() == before
    finally:
        holder.communicate("\n", timeout=60)


# ------------------------------------------------------------------ 6. one env, two threads

def _hammer(step, n_threads: int = 2, steps: int = 150) -> list:
    errors, barrier = [], threading.Barrier(n_threads)

    def work():
        barrier.wait()
        for _ in range(steps):
            try:
                step()
            except RuntimeError as e:
                errors.append(str(e))
    threads = [threading.Thread(target=work) for _ in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return errors


def test_one_batched_env_from_two_threads_is_a_clear_error_not_a_crash():
    zeros = np.zeros((2, envs.ACTION_SIZE), np.float32)
    # The C++ guard (the raw binding, without the Python layer's lock).
    raw = cpgwalk._core.BatchedEnv("a", 2, 1, 0, model_path=cpgwalk.paths.coman_urdf())
    raw.reset(0)
    errors = _hammer(lambda: raw.step(zeros))
    assert errors and all("BatchedEnv used from two threads at once" in e for e in errors)
    # The Python BatchedEnv (whose lock also covers the copy of the outputs).
    env = envs.BatchedEnv("a", 2, 1, 0)
    env.reset(0)
    errors = _hammer(lambda: env.step(zeros))
    assert errors and all("BatchedEnv used from two threads at once" in e for e in errors)
    assert np.isfinite(env.step(zeros).observations).all()  # still usable afterwards


def test_one_gymnasium_env_from_two_threads_is_a_clear_error_not_a_crash():
    pytest.importorskip("gymnasium")
    env = envs.ComanEnv("a")
    env.reset(seed=0)
    zero = np.zeros(envs.ACTION_SIZE, np.float32)
    errors = _hammer(lambda: env.step(zero))
    assert errors and all("used from two threads at once" in e for e in errors)


# ------------------------------------------------------------------ 7. bad data

def _results_file(tmp_path) -> Path:
    results = tmp_path / "r.jsonl"
    assert cli.main(["evaluate", "--policy", "baseline", "--episodes", "2", "--scenarios", "a", "--forces", "0",
                     "--cap", "0.5", "--num-envs", "2", "--results", str(results), "--quiet", "--json"]) == 0
    return results


def test_an_edited_results_file_is_refused_naming_the_line_and_field(tmp_path, capsys):
    good = _results_file(tmp_path)
    lines = good.read_text().splitlines()
    chunk = json.loads(lines[1])
    assert chunk["type"] == "chunk"
    edits = {"duration": (lambda c: c["episodes"][0].update(duration_s=1e9), "duration_s = 1000000000.0 is outside"),
             "nan": (lambda c: c["episodes"][0].update(reward=float("nan")), "reward = nan is not finite"),
             "missing": (lambda c: c["episodes"][1].pop("capped"), "episode 1: without the field 'capped'"),
             "field": (lambda c: c.pop("seed"), "chunk record without the field 'seed'"),
             "type": (lambda c: c.update(chunk="0"), "'chunk' = '0' has the wrong type")}
    args = ["evaluate", "--policy", "baseline", "--episodes", "2", "--scenarios", "a", "--forces", "0",
            "--cap", "0.5", "--num-envs", "2", "--quiet"]
    for name, (edit, message) in edits.items():
        c = json.loads(lines[1])
        edit(c)
        bad = tmp_path / f"{name}.jsonl"
        bad.write_text("\n".join([lines[0], json.dumps(c), *lines[2:]]) + "\n")
        assert cli.main([*args, "--results", str(bad)]) == 2
        err = capsys.readouterr().err
        assert f"{bad}: line 2" in err and message in err, err


def _edited_policy(tmp_path, name: str, edit) -> Path:
    d = torch.load(SHIPPED_POLICY, weights_only=True)
    edit(d)
    path = tmp_path / f"{name}.pt"
    torch.save(d, path)
    return path


def test_a_policy_with_bad_numbers_is_refused_when_read_and_not_exported(tmp_path, capsys):
    def nan_weight(d):
        k = next(iter(d["policy"]))
        d["policy"][k] = d["policy"][k].clone()
        d["policy"][k].view(-1)[3] = float("nan")
    cases = {"nan": (nan_weight, "holds NaN or infinite values"),
             "negvar": (lambda d: d["normalizer"]["var"].__setitem__(5, -1.0), "var[5] is negative"),
             "clip0": (lambda d: d["normalizer"].update(clip=0.0), "clip must be > 0"),
             "eps": (lambda d: d["normalizer"].update(epsilon=float("inf")), "epsilon must be > 0")}
    for name, (edit, message) in cases.items():
        path = _edited_policy(tmp_path, name, edit)
        with pytest.raises(ValueError, match=rf"{path.name}: .*{re.escape(message)}"):
            LoadedPolicy(path)
        out = tmp_path / f"{name}.txt"
        assert cli.main(["export-policy", str(path), "--out", str(out)]) == 2 and not out.exists()
        assert message in capsys.readouterr().err
    # The C++ reader refuses clip 0 in an export.
    from cpgwalk.rl.export import export_mlp_text
    text = export_mlp_text(SHIPPED_POLICY, tmp_path / "good.txt").read_text()
    head, rest = text.split("\n", 2)[1], text.split("\n", 2)
    assert " clip 10.0 " in head
    (tmp_path / "clip0.txt").write_text("\n".join([rest[0], head.replace(" clip 10.0 ", " clip 0 "), rest[2]]))
    with pytest.raises(ValueError, match=r"clip0.txt.*clip must be > 0"):
        cpgwalk._core.MlpPolicy(str(tmp_path / "clip0.txt"))


def test_counts_and_durations_are_bounded_before_any_file_is_created(tmp_path, capsys):
    results = tmp_path / "r.jsonl"
    cases = [(["evaluate", "--episodes", "1000000000"], "--episodes must be an integer in [1, 100000]"),
             (["evaluate", "--cap", "1e12"], "--cap must be in (0, 100000] seconds"),
             (["evaluate", "--push-interval-s", "-1"], "--push-interval-s must be in (0, 100000]"),
             (["evaluate", "--push-duration-s", "5"], "--push-duration-s must be in (0, --push-interval-s"),
             (["evaluate", "--chunk-episodes", "10000000"], "--chunk-episodes must be in [1, 100000]")]
    for argv, message in cases:
        assert cli.main([*argv, "--policy", "baseline", "--results", str(results), "--quiet"]) == 2, argv
        assert message in capsys.readouterr().err, argv
        assert not results.exists()
    run = tmp_path / "run"
    for flag, value in (("--steps-per-env", 10 ** 12), ("--epochs", 10 ** 12), ("--max-episode-s", 1e12)):
        assert cli.main(["train", "--run-dir", str(run), flag, str(value), "--quiet"]) == 2
        assert flag in capsys.readouterr().err
        assert not run.exists()
    assert cli.main(["train", "--run-dir", str(run), "--num-envs", "1024", "--steps-per-env", "65536"]) == 2
    assert "samples per update; at most" in capsys.readouterr().err and not run.exists()


def test_a_markdown_table_is_printed_when_it_cannot_be_written(tmp_path, capsys, monkeypatch):
    """With --markdown alone, a disk full at the end does not lose the evaluation: the table
    goes to stdout, and the error names the file."""
    import errno
    import cpgwalk.cli.evaluate as evaluate_cli
    md = tmp_path / "t.md"

    def full(path, data):
        raise OSError(errno.ENOSPC, f"writing {path} failed: No space left on device")
    monkeypatch.setattr(evaluate_cli, "write_atomic", full)
    assert cli.main(["evaluate", "--policy", "baseline", "--episodes", "1", "--scenarios", "a", "--forces",
                     "0", "--cap", "0.5", "--markdown", str(md), "--quiet"]) == 1
    out, err = capsys.readouterr()
    assert "| Force |" in out  # the table
    assert f"writing {md} failed: No space left on device" in err


def test_disk_errors_name_the_file(tmp_path):
    if not Path("/dev/full").exists():
        pytest.skip("no /dev/full")
    # /dev/full fails every write with ENOSPC; the error names the destination.
    with pytest.raises(OSError, match=r"writing .*out.bin failed: No space left on device"):
        with atomic_open(tmp_path / "out.bin") as fh:
            os.dup2(os.open("/dev/full", os.O_WRONLY), fh.fileno())
            fh.write(b"x" * 100_000)


def test_a_sweep_into_a_folder_of_other_settings_is_refused(tmp_path):
    from cpgwalk.rl.sweep import run_sweep
    out = tmp_path / "sweep"
    out.mkdir()
    specs = [{"run_dir": str(out / "ppo-b64-s0"), "config": json.loads(TrainConfig(**TINY).to_json())}]
    (out / "sweep.json").write_text(json.dumps(specs))
    with pytest.raises(ValueError, match=r"holds a sweep with other settings \(differing: the set of runs"):
        run_sweep(out, ["ppo"], [128], [0], total_steps=256, scenario="a", num_envs=2)
    assert json.loads((out / "sweep.json").read_text()) == specs


def test_gymnasium_conventions(tmp_path):
    gym = pytest.importorskip("gymnasium")
    env = gym.make(envs.ENV_IDS["a"], render_mode=None)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="render_mode 'human' is not supported"):
        envs.ComanEnv("a", render_mode="human")
    with pytest.raises(ValueError, match=r"reset: unknown options \['flat'\]"):
        env.reset(options={"flat": True})
    with pytest.raises(ValueError, match=r"num_envs must be an integer in \[1, 1024\], got -1"):
        gym.make_vec(envs.ENV_IDS["a"], num_envs=-1)
    vec = envs.ComanVectorEnv("a", num_envs=2)
    with pytest.raises(RuntimeError, match=r"step\(\) before reset\(\)"):
        vec.step(np.zeros((2, envs.ACTION_SIZE), np.float32))
    a, _ = vec.reset(seed=[7, 8])
    b, _ = vec.reset(seed=7)
    assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="a list must be"):
        vec.reset(seed=[7, 3])
    with pytest.raises(ValueError, match="unknown options"):
        vec.reset(options={"x": 1})
