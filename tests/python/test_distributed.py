"""Training and evaluation on a real Ray cluster (2 CPUs, on 127.0.0.1, started here):
a run with Ray workers is the local run bit for bit; a learner killed with SIGKILL
resumes exactly; a run resumes with another worker count; a worker killed mid-run is
replaced and the run goes on; a Ray evaluation equals the local one row for row, with
the same results file and table; bad inputs fail naming the flag; without --ray, Ray is
never imported."""
import base64
import csv
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

import pytest

torch = pytest.importorskip("torch")

from cpgwalk import cli  # noqa: E402
from cpgwalk.rl.config import ConfigError, TrainConfig  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

# Scenario b with a 1.5 s time limit: within 64 steps per env the episodes end both by
# falls and by the limit, so the final observations and both bootstraps cross the wire.
TINY = dict(scenario="b", algorithm="ppo+psl", symmetry_weight=0.05, total_steps=6 * 4 * 64, num_envs=4,
            num_threads=1, steps_per_env=64, epochs=2, minibatches=2, checkpoint_every=2, hidden=[16, 16],
            tensorboard=False, seed=3, max_episode_s=1.5)
LEARNED = ["update", "steps", "episodes", "reward_per_episode", "episode_s", "policy_loss", "value_loss",
           "symmetry_loss", "entropy", "approx_kl", "clip_fraction", "learning_rate", "std"]


@pytest.fixture(scope="module")
def cluster(ray_module):
    """A one-node Ray cluster of 2 CPUs on 127.0.0.1; yields its address for other drivers."""
    ray = ray_module
    ctx = ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
    address = ctx.address_info["gcs_address"]
    assert address.startswith("127.0.0.1:"), address
    yield address
    ray.shutdown()


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The local trainer's run of TINY."""
    run = tmp_path_factory.mktemp("local") / "run"
    trainer = Trainer(TrainConfig(**TINY), run, quiet=True)
    trainer.run()
    return {"run": run, "recent": list(trainer.recent)}


def progress(run):
    with open(run / "progress.csv", newline="") as fh:
        return [{k: r[k] for k in LEARNED} for r in csv.DictReader(fh)]


def assert_same_run(a, b):
    """Same final policy and normalizer, same optimizer and RNG state at the last
    checkpoint, same learning figures in every progress row."""
    pa, pb = (torch.load(r / "policy.pt", weights_only=False) for r in (a, b))
    for k in pa["policy"]:
        assert torch.equal(pa["policy"][k], pb["policy"][k]), k
    assert pa["normalizer"] == pb["normalizer"]
    ca, cb = (torch.load(r / "checkpoint.pt", weights_only=False) for r in (a, b))
    for net in ("policy", "value"):
        for k in ca["agent"][net]:
            assert torch.equal(ca["agent"][net][k], cb["agent"][net][k]), (net, k)
    sa, sb = ca["agent"]["optimizer"]["state"], cb["agent"]["optimizer"]["state"]
    for i in sa:
        for k in ("exp_avg", "exp_avg_sq"):
            assert torch.equal(sa[i][k], sb[i][k]), (i, k)
    assert torch.equal(ca["rng"]["generator"], cb["rng"]["generator"])
    assert ca["recent"] == cb["recent"]
    assert progress(a) == progress(b)


@pytest.mark.parametrize("workers", [2, 1])
@pytest.mark.slow
def test_ray_workers_equal_the_local_trainer_bit_for_bit(cluster, reference, tmp_path, workers):
    from cpgwalk.rl.distributed import DistributedTrainer
    run = tmp_path / "dist"
    trainer = DistributedTrainer(TrainConfig(**TINY, ray=cluster, workers=workers), run, quiet=True)
    trainer.run()
    assert trainer.steps_done == TINY["total_steps"]
    # Both kinds of episode end happened (falls before 1.5 s, the time limit at 1.5 s).
    durations = [s for _, s in reference["recent"]]
    assert any(s < 1.5 for s in durations) and any(abs(s - 1.5) < 1e-9 for s in durations)
    assert list(trainer.recent) == reference["recent"]
    assert_same_run(reference["run"], run)
    with open(run / "distributed.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 6 and all(int(r["workers"]) == workers and int(r["replaced"]) == 0 for r in rows)
    assert not (run / "workers.log").exists()


def test_ray_workers_equal_the_local_trainer_on_the_cpp_rollout_path(cluster, tmp_path):
    """rollout: cpp (the policy acting in the C++ env): 2 workers, each running its envs'
    rollouts in C++ on its share of the noise, give the local run on the same path bit
    for bit (a row's action depends on that row only; the learner computes the log-probs)."""
    from cpgwalk.rl.distributed import DistributedTrainer
    cfg = dict(TINY, rollout="cpp", total_steps=4 * 4 * 64)
    local = Trainer(TrainConfig(**cfg), tmp_path / "local", quiet=True)
    local.run()
    trainer = DistributedTrainer(TrainConfig(**cfg, ray=cluster, workers=2), tmp_path / "dist", quiet=True)
    trainer.run()
    assert list(trainer.recent) == list(local.recent) and len(local.recent) > 0
    assert_same_run(tmp_path / "local", tmp_path / "dist")


def _wait_for(path, rows=None, timeout=180.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if path.exists() and (rows is None or len(path.read_text().splitlines()) > rows):
            return True
        time.sleep(0.02)
    return False


@pytest.mark.slow
def test_a_learner_killed_with_sigkill_resumes_exactly(cluster, reference, tmp_path):
    """The real command, as a second driver on the test's cluster: killed after its first
    checkpoint, resumed with the same workers, it ends where the local run ends."""
    (tmp_path / "cfg.json").write_text(json.dumps(dict(TINY, ray=cluster, workers=2)))
    run = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "cpgwalk", "train", "--config", str(tmp_path / "cfg.json"),
                             "--run-dir", str(run), "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        assert _wait_for(run / "checkpoint.pt"), "no checkpoint within 180 s"
        assert _wait_for(run / "progress.csv", rows=3)  # header + 2 updates: into the next ones
    finally:
        proc.send_signal(signal.SIGKILL)
        _, err = proc.communicate()
    assert not (run / "policy.pt").exists(), f"finished before it was killed: make it longer ({err[-500:]})"
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--resume", str(run), "--quiet"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    summary = json.loads(r.stdout)
    assert summary["steps"] == TINY["total_steps"] and summary["distributed"]["workers_replaced"] == 0
    assert_same_run(reference["run"], run)


@pytest.mark.slow
def test_a_run_resumes_with_another_number_of_workers(cluster, reference, tmp_path):
    """Half the run locally, the rest on 2 Ray workers (the flags of --resume): the same run."""
    from cpgwalk.rl.distributed import DistributedTrainer, make_trainer
    run = tmp_path / "mixed"
    Trainer(TrainConfig(**dict(TINY, total_steps=2 * 4 * 64)), run, quiet=True).run()
    cfg = json.loads((run / "config.json").read_text())
    (run / "config.json").write_text(json.dumps(dict(cfg, total_steps=TINY["total_steps"])))
    trainer = make_trainer(None, run, resume=True, quiet=True, changes={"ray": cluster, "workers": 2})
    assert isinstance(trainer, DistributedTrainer)
    trainer.run()
    saved = json.loads((run / "config.json").read_text())
    assert (saved["ray"], saved["workers"]) == (cluster, 2)
    assert_same_run(reference["run"], run)
    # And back to the local trainer: --ray none.
    assert type(make_trainer(None, run, resume=True, quiet=True, changes={"ray": "none"})) is Trainer


@pytest.mark.slow
def test_a_killed_worker_is_replaced_and_the_run_goes_on(cluster, reference, tmp_path):
    from cpgwalk.rl.distributed import WORKERS_LOG, DistributedTrainer
    cfg = TrainConfig(**dict(TINY, total_steps=14 * 4 * 64, ray=cluster, workers=2))
    run = tmp_path / "faulty"
    trainer = DistributedTrainer(cfg, run, quiet=True)
    victim = trainer.pool.worker_pids()[1]
    killed = threading.Event()

    def kill_after_two_updates():
        if _wait_for(run / "progress.csv", rows=2):
            os.kill(victim, signal.SIGKILL)  # the actor's process, mid-run
            killed.set()

    killer = threading.Thread(target=kill_after_two_updates, daemon=True)
    killer.start()
    trainer.run()
    killer.join()
    assert killed.is_set()
    assert trainer.steps_done == cfg.total_steps
    assert trainer.pool.replacements >= 1 and trainer.pool.worker_pids()[1] != victim
    log = (run / WORKERS_LOG).read_text()
    assert f"worker 1 (pid {victim} " in log and "was lost" in log and "collected again" in log
    fault_update = int(log.split("update ", 1)[1].split(":", 1)[0])
    rows = progress(run)
    assert len(rows) == 14 and all(r["policy_loss"] not in ("", "nan") for r in rows)
    with open(run / "distributed.csv", newline="") as fh:
        assert int(list(csv.DictReader(fh))[fault_update - 1]["replaced"]) >= 1
    # Up to the fault it is the local run.
    ref = progress(reference["run"])
    upto = min(fault_update - 1, len(ref))
    assert upto >= 2 and rows[:upto] == ref[:upto]


@pytest.mark.slow
def test_too_few_cpus_for_the_workers_is_a_clear_error(cluster, tmp_path):
    from cpgwalk.rl.distributed import make_trainer
    cfg = TrainConfig(**dict(TINY, num_threads=2, ray=cluster, workers=2))
    with pytest.raises(ConfigError, match=r"need 4 CPUs; the Ray cluster .* has 2"):
        make_trainer(cfg, tmp_path / "big", quiet=True)


# ---------------------------------------------------------------- evaluation

EVAL = ["evaluate", "--scenarios", "a", "b", "--forces", "0", "300", "--episodes", "3", "--cap", "3",
        "--num-envs", "2", "--chunk-episodes", "2", "--seed", "5", "--threads", "1", "--quiet", "--json"]


def _evaluate(capsys, *args):
    rc = cli.main([*EVAL, *args])
    out, err = capsys.readouterr()
    assert rc == 0, err
    return json.loads(out)


@pytest.mark.slow
def test_ray_evaluation_equals_the_local_one_row_for_row(cluster, reference, tmp_path, capsys):
    policies = ["--policy", "baseline", str(reference["run"] / "policy.pt")]
    local = _evaluate(capsys, *policies, "--results", str(tmp_path / "local.jsonl"),
                      "--markdown", str(tmp_path / "local.md"))
    remote = _evaluate(capsys, *policies, "--results", str(tmp_path / "ray.jsonl"),
                       "--markdown", str(tmp_path / "ray.md"), "--ray", cluster)
    assert remote["ray"]["tasks"] == 2 * 2 * 2 * 2  # policies x scenarios x forces x chunks
    assert len(local["rows"]) == 8 and remote["rows"] == local["rows"]
    assert (tmp_path / "ray.jsonl").read_bytes() == (tmp_path / "local.jsonl").read_bytes()
    assert (tmp_path / "ray.md").read_text() == (tmp_path / "local.md").read_text()
    # The trained policy and the baseline did differ (the policy file did reach the tasks).
    assert remote["rows"][0]["mean_reward"] != remote["rows"][4]["mean_reward"]
    # The physics preset reaches the tasks too.
    other = ["--policy", "baseline", "--physics", "iterations20", "--scenarios", "b", "--forces", "300"]
    local = _evaluate(capsys, *other)["rows"]
    assert _evaluate(capsys, *other, "--ray", cluster)["rows"] == local
    assert local[0]["physics_preset"] == "iterations20" and local[0] != remote["rows"][3]


@pytest.mark.slow
def test_ray_tops_up_short_configurations_as_the_local_evaluator_does(cluster, tmp_path, capsys):
    """The paper protocol's top-up on Ray: (b) is short for the baseline and gets the extra
    episodes, (a) is not; the same rows and the same results file as locally."""
    args = ["--policy", "baseline", "--forces", "0", "--cap", "12", "--episodes-short", "5", "--short-s", "11"]
    local = _evaluate(capsys, *args, "--results", str(tmp_path / "local.jsonl"))
    remote = _evaluate(capsys, *args, "--results", str(tmp_path / "ray.jsonl"), "--ray", cluster)
    assert [r["episodes"] for r in local["rows"]] == [3, 5] and remote["rows"] == local["rows"]
    assert (tmp_path / "ray.jsonl").read_bytes() == (tmp_path / "local.jsonl").read_bytes()


@pytest.mark.slow
def test_ray_and_local_evaluations_resume_each_other(cluster, tmp_path, capsys):
    """A results file begun on Ray is completed locally, and the other way round."""
    whole = _evaluate(capsys, "--policy", "baseline")["rows"]
    first = tmp_path / "ray_first.jsonl"
    assert _evaluate(capsys, "--policy", "baseline", "--forces", "0", "--results", str(first),
                     "--ray", cluster)["rows"] == whole[0::2]  # (a, 0 N) and (b, 0 N)
    rest = _evaluate(capsys, "--policy", "baseline", "--results", str(first))
    assert rest["rows"] == whole and rest["episodes_reused"] == 2 * 3  # (a, 0) and (b, 0)
    second = tmp_path / "local_first.jsonl"
    _evaluate(capsys, "--policy", "baseline", "--scenarios", "a", "--results", str(second))
    rest = _evaluate(capsys, "--policy", "baseline", "--results", str(second), "--ray", cluster)
    assert rest["rows"] == whole and rest["episodes_reused"] == 2 * 3 and rest["ray"]["tasks"] == 2 * 2


UUID = re.compile(rb"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")
BLOB = re.compile(r'"([A-Za-z0-9+/=]{200,})"')


def replay_content(path):
    """A replay without the viewer's object ids: meshcat names every object with a
    time-based UUID, inside the base64 msgpack blobs, so two recordings of the same episode
    differ there and only there."""
    text = path.read_text()
    blobs = [UUID.sub(b"<uuid>", base64.b64decode(m.group(1))) for m in BLOB.finditer(text)]
    return BLOB.sub('""', text), blobs


@pytest.mark.slow
def test_ray_evaluation_writes_the_same_replays(cluster, tmp_path, capsys):
    args = ["--policy", "baseline", "--scenarios", "a", "--forces", "0"]
    local = _evaluate(capsys, *args, "--record", str(tmp_path / "local"))
    remote = _evaluate(capsys, *args, "--record", str(tmp_path / "ray"), "--ray", cluster)
    assert remote["rows"] == local["rows"]
    assert set(remote["replays"]) == set(local["replays"]) == {"baseline/a/0"}
    (name,) = [p.name for p in (tmp_path / "local").iterdir()]
    html, blobs = replay_content(tmp_path / "ray" / name)
    assert len(blobs) > 10 and (html, blobs) == replay_content(tmp_path / "local" / name)


# ---------------------------------------------------------------- bad inputs, no Ray without --ray

@pytest.mark.parametrize("flags, message", [
    (["--workers", "0", "--ray", "auto"], "'workers' = 0: must be an integer >= 1 (--workers"),
    (["--workers", "3", "--ray", "auto"], "'workers' = 3: must divide num_envs = 4"),
    (["--workers", "2"], "'workers' = 2: needs 'ray' (--ray ADDRESS|auto|local)"),
])
def test_bad_worker_flags_fail_before_any_work(tmp_path, capsys, flags, message):
    rc = cli.main(["train", "--scenario", "a", "--num-envs", "4", "--run-dir", str(tmp_path / "r"), *flags])
    _, err = capsys.readouterr()
    assert rc == 2 and message in err, err
    assert not (tmp_path / "r").exists()


NO_RAY = "import sys; sys.modules['ray'] = None; from cpgwalk.cli import main; sys.exit(main(sys.argv[1:]))"


@pytest.mark.parametrize("args", [
    ["train", "--scenario", "a", "--num-envs", "2", "--workers", "2", "--ray", "auto"],
    ["evaluate", "--policy", "baseline", "--scenarios", "a", "--episodes", "1", "--ray", "auto"],
])
@pytest.mark.slow  # many console processes, each paying the imports
def test_ray_flag_without_ray_installed_is_a_clear_error(tmp_path, args):
    r = subprocess.run([sys.executable, "-c", NO_RAY, *args, *(["--run-dir", str(tmp_path / "r")]
                                                               if args[0] == "train" else [])],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "--ray needs Ray, which is not installed" in r.stderr and "pip install 'cpgwalk[ray]'" in r.stderr
    assert not (tmp_path / "r").exists() and not (tmp_path / "runs").exists()


@pytest.mark.slow
def test_without_ray_flag_ray_is_never_imported(tmp_path):
    code = ("import sys; from cpgwalk.cli import main; "
            f"assert main(['train', '--scenario', 'a', '--num-envs', '2', '--steps-per-env', '16', "
            f"'--total-steps', '32', '--minibatches', '2', '--epochs', '1', '--quiet', '--run-dir', "
            f"{str(tmp_path / 'r')!r}]) == 0; "
            "assert main(['evaluate', '--policy', 'baseline', '--scenarios', 'a', '--forces', '0', "
            "'--episodes', '1', '--cap', '1', '--num-envs', '1', '--quiet']) == 0; "
            "assert 'ray' not in sys.modules, 'ray was imported'")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]


NICENESS = ("import os, ray; from cpgwalk.rl.distributed import connect; "
            "assert connect(ray, 'local'); "
            "print('worker nice', ray.get(ray.remote(num_cpus=0)(lambda: os.nice(0)).remote())); ray.shutdown()")


@pytest.mark.parametrize("setting, increment", [(None, 0), ("7", 7)])
@pytest.mark.slow
def test_a_local_cluster_runs_its_workers_at_the_drivers_priority(ray_module, tmp_path, setting, increment):
    # Ray's default is nice 15, where beside any other process the rollouts all but stop;
    # a user's RAY_worker_niceness is kept.
    env = {k: v for k, v in os.environ.items() if k != "RAY_worker_niceness"}
    if setting is not None:
        env["RAY_worker_niceness"] = setting
    r = subprocess.run([sys.executable, "-c", NICENESS], capture_output=True, text=True, cwd=tmp_path, env=env,
                       timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert f"worker nice {min(os.nice(0) + increment, 19)}" in r.stdout, r.stdout
