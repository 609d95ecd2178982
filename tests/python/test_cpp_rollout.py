"""Rollouts in C++ (rl/cpp_rollout.py, `rollout: cpp`): the C++ policy's actions equal
torch's on recorded observations; a C++ rollout equals the Python loop's (same weights,
same noise) step for step to float tolerance; on the new path a run resumes bit for bit,
a mixed batch trains, and the first update equals the Python path's to tolerance; bad
inputs are refused by name. (Ray workers on the new path: tests/python/test_distributed.py.)"""
import json

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from cpgwalk.envs import ACTION_SIZE, OBSERVATION_SIZE, BatchedEnv, RolloutPolicy  # noqa: E402
from cpgwalk.rl.agent import PpoAgent  # noqa: E402
from cpgwalk.rl.config import ConfigError, TrainConfig  # noqa: E402
from cpgwalk.rl.cpp_rollout import (draw_noise, fill_log_probs, policy_arrays, rollout_policy,  # noqa: E402
                                    run_cpp_rollout)
from cpgwalk.rl.trainer import Trainer, apply_resume_changes, collect_rollout  # noqa: E402

TINY = dict(scenario="b", total_steps=4 * 2 * 64, num_envs=2, num_threads=1, steps_per_env=64, epochs=2,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=3, rollout="cpp")


def acting_agent(activation="tanh", hidden=(32, 32), seed=0, gain=30.0):
    """A fresh agent whose means are not all near zero (the output layer's initial gain is
    0.01; `gain` multiplies it), so that the comparison sees the whole network."""
    torch.manual_seed(seed)
    cfg = TrainConfig(hidden=list(hidden), activation=activation, init_log_std=-1.5)
    agent = PpoAgent(cfg, OBSERVATION_SIZE, ACTION_SIZE, mirrors=[])
    with torch.no_grad():
        agent.policy.mean_net[-1].weight.mul_(gain)
        agent.policy.log_std.copy_(torch.linspace(-2.0, -1.0, ACTION_SIZE))
    return agent


@pytest.fixture(scope="module")
def recorded():
    """Observations of walks under random residuals, pushes and sensor noise."""
    env = BatchedEnv("b", num_envs=4, seed=1, observation_noise=0.1, push_force_n=200.0)
    rng = np.random.default_rng(0)
    obs = [env.reset(1)]
    for _ in range(60):
        obs.append(env.step(rng.uniform(-0.5, 0.5, (4, ACTION_SIZE)).astype(np.float32)).observations)
    return np.concatenate(obs).astype(np.float32)


@pytest.mark.parametrize("activation", ["tanh", "elu", "relu"])
def test_cpp_actions_equal_torch_on_recorded_observations(recorded, activation):
    agent = acting_agent(activation)
    agent.normalizer.update(recorded)
    agent.sync_normalizer()
    policy = rollout_policy(policy_arrays(agent))
    assert (policy.observation_size, policy.action_size) == (OBSERVATION_SIZE, ACTION_SIZE)
    with torch.no_grad():
        torch_mean = agent.policy_on_raw(torch.as_tensor(recorded))[0].numpy()
    cpp_mean = policy.mean(recorded)
    assert np.abs(torch_mean).max() > 0.3  # the network is exercised, not near zero
    assert np.abs(cpp_mean - torch_mean).max() < 2e-6
    noise = torch.randn(recorded.shape[0], ACTION_SIZE, generator=torch.Generator().manual_seed(2)).numpy()
    torch_action, _ = agent.act(recorded, noise=noise)
    cpp_action = cpp_mean + noise * policy_arrays(agent)["action_std"]
    assert np.abs(cpp_action - torch_action).max() < 2e-6


def test_a_cpp_rollout_equals_the_python_loop_step_for_step():
    """Same envs, weights and noise: the C++ rollout and the trainer's Python loop give the
    same rollout to float tolerance. The actions differ from torch's in the last bits and
    the closed loop (policy and contact dynamics) amplifies that step by step, so the
    comparison holds over episodes of 0.3 s (15 steps; the envs are reset 3 times in the
    45 steps, auto-reset included); over seconds the two drift apart as chaotic
    trajectories do (measured: an observation entry 1e-4 apart after 0.3 s grows to O(1)
    within 1 s under a policy of this gain)."""
    agent = acting_agent(hidden=(64, 64), gain=3.0)
    T, N = 45, 3
    make = lambda: BatchedEnv("b", num_envs=N, seed=5, max_episode_s=0.3, push_force_n=150.0)  # noqa: E731
    env_py, env_cpp = make(), make()
    obs_py, obs_cpp = env_py.reset(9), env_cpp.reset(9)
    assert np.array_equal(obs_py, obs_cpp)
    agent.normalizer.update(obs_py)  # some statistics that are not the identity
    agent.sync_normalizer()
    noise = draw_noise(torch.Generator().manual_seed(4), T, N, ACTION_SIZE)
    py = collect_rollout(env_py, lambda o, t: agent.act(o, noise=noise[t]), obs_py, T)
    cpp = run_cpp_rollout(env_cpp, agent, obs_cpp, noise)
    assert not cpp.log_probs.any()  # the learner's job
    fill_log_probs(agent, cpp)
    assert np.array_equal(py.done, cpp.done) and np.array_equal(py.terminated, cpp.terminated)
    assert py.done.sum() == 3 * N  # every env was reset 3 times (the 0.3 s limit)
    assert np.abs(py.actions).max() > 0.3
    assert np.abs(py.actions[0] - cpp.actions[0]).max() < 1e-6  # the same observations: float rounding only
    for name, tol in [("actions", 2e-4), ("obs", 2e-3), ("next_obs", 2e-3), ("last_obs", 2e-3),
                      ("rewards", 2e-4), ("log_probs", 1e-4)]:
        a, b = getattr(py, name), getattr(cpp, name)
        assert a.shape == b.shape and a.dtype == b.dtype, name
        assert np.abs(a - b).max() < tol, (name, np.abs(a - b).max())


def test_rollout_inputs_are_checked_by_name():
    env = BatchedEnv("a", num_envs=2, seed=0)
    obs = env.reset(0)
    arrays = policy_arrays(acting_agent(hidden=(8,)))
    policy = rollout_policy(arrays)
    noise = np.zeros((3, 2, ACTION_SIZE), np.float32)
    with pytest.raises(ValueError, match=r"noise: expected shape \(any, 2, %d\)" % ACTION_SIZE):
        env.rollout(policy, obs, noise[:, :1])
    with pytest.raises(ValueError, match=r"observations: expected shape \(2, %d\)" % OBSERVATION_SIZE):
        env.rollout(policy, obs[:1], noise)
    bad = noise.copy()
    bad[2, 1, 0] = np.nan
    with pytest.raises(ValueError, match=r"noise\[2, 1, 0\] is not finite"):
        env.rollout(policy, obs, bad)
    with pytest.raises(ValueError, match="activation 'swish'"):
        rollout_policy(dict(arrays, activation="swish"))
    w, b = arrays["layers"][0]
    with pytest.raises(ValueError, match=r"layers\[0\] bias: expected shape \(8,\)"):
        rollout_policy(dict(arrays, layers=[(w, b[:3]), arrays["layers"][1]]))
    with pytest.raises(ValueError, match=r"obs_std\[4\] = 0.000000 must be > 0"):
        rollout_policy(dict(arrays, obs_std=np.where(np.arange(OBSERVATION_SIZE) == 4, 0.0, 1.0)))
    small = RolloutPolicy([(np.ones((2, 3), np.float32), np.zeros(2, np.float32))], "tanh", np.zeros(3),
                          np.ones(3), 10.0, np.ones(2))
    with pytest.raises(ValueError, match="the policy takes 3 observations and gives 2 actions"):
        env.rollout(small, obs, noise)
    # Nothing moved: the env still stands where its reset left it.
    assert np.array_equal(env.step(np.zeros((2, ACTION_SIZE), np.float32)).observations,
                          BatchedEnv("a", num_envs=2, seed=0).step(np.zeros((2, ACTION_SIZE), np.float32)).observations)


def test_the_rollout_setting_is_checked_and_not_resumable():
    with pytest.raises(ConfigError, match="'rollout' = 'torch': must be one of"):
        TrainConfig(rollout="torch").validate()
    with pytest.raises(ConfigError, match="rollout"):
        apply_resume_changes(TrainConfig(), {"rollout": "cpp"})


def _state(run):
    return torch.load(run / "policy.pt", weights_only=False)["policy"]


def _learned(run):
    return [r.split(",")[:2] + r.split(",")[4:] for r in (run / "progress.csv").read_text().splitlines()]


def test_a_run_on_the_cpp_path_resumes_bit_for_bit(tmp_path):
    Trainer(TrainConfig.from_dict(TINY), tmp_path / "whole", quiet=True).run()
    Trainer(TrainConfig.from_dict(dict(TINY, total_steps=2 * 2 * 64)), tmp_path / "split", quiet=True).run()
    Trainer(None, tmp_path / "split", resume=True, quiet=True, changes={"total_steps": TINY["total_steps"]}).run()
    assert json.loads((tmp_path / "split" / "config.json").read_text())["rollout"] == "cpp"
    a, b = _state(tmp_path / "whole"), _state(tmp_path / "split")
    for k in a:
        assert torch.equal(a[k], b[k]), k
    assert _learned(tmp_path / "whole") == _learned(tmp_path / "split")


def test_a_mixed_batch_trains_on_the_cpp_path(tmp_path):
    cfg = TrainConfig.from_dict(dict(TINY, num_envs=4, num_threads=2, scenario=["b", "a", "b", "a"],
                                     push_force_n=[0.0, 0.0, 300.0, 300.0], max_episode_s=1.0))
    trainer = Trainer(cfg, tmp_path / "mixed", quiet=True)
    row = trainer.run()
    assert row["steps"] == cfg.total_steps and np.isfinite(row["reward_per_episode"])
    # 2 updates of 64 steps of 0.02 s between resets: every env ends 2 episodes of 1 s (or falls sooner).
    assert len(trainer.recent) >= 2 * 4 and all(s <= 1.0 + 1e-9 for _, s in trainer.recent)


def test_the_first_update_is_the_same_on_both_paths(tmp_path):
    """One update from the same seed on each path: the policies after it agree to a small
    fraction of how far the update moved them (the rollouts agree to float tolerance)."""
    one = dict(TINY, total_steps=2 * 64, hidden=[32, 32], max_episode_s=0.6, epochs=4)
    Trainer(TrainConfig.from_dict(dict(one, rollout="python")), tmp_path / "py", quiet=True).run()
    Trainer(TrainConfig.from_dict(one), tmp_path / "cpp", quiet=True).run()
    torch.manual_seed(one["seed"])  # the trainer's initial networks: the same seed, the same draws
    start = PpoAgent(TrainConfig.from_dict(one), OBSERVATION_SIZE, ACTION_SIZE, mirrors=[]).policy.state_dict()
    py, cpp = _state(tmp_path / "py"), _state(tmp_path / "cpp")
    moved = max((py[k] - start[k]).abs().max().item() for k in py)
    apart = max((py[k] - cpp[k]).abs().max().item() for k in py)
    assert moved > 1e-4, moved  # the update did move the policy
    assert apart < 0.02 * moved, (apart, moved)


def test_a_run_switches_to_the_cpp_path_by_a_recorded_fork(tmp_path):
    """A run keeps its path on resume; the switch of a run to the C++ path is a fork, which
    records it (`forked_from`: rollout python -> cpp) and trains on the new path from there."""
    import subprocess
    import sys
    src = tmp_path / "source"
    Trainer(TrainConfig.from_dict(dict(TINY, rollout="python", total_steps=2 * 2 * 64)), src, quiet=True).run()
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--quiet", "--fork-from", str(src), "--run-dir",
                        str(tmp_path / "fork"), "--total-steps", str(4 * 2 * 64), "--rollout", "cpp"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    cfg = json.loads((tmp_path / "fork" / "config.json").read_text())
    assert cfg["rollout"] == "cpp" and cfg["forked_from"][0]["changed"] == {"rollout": ["python", "cpp"]}
    assert len(_learned(tmp_path / "fork")) == 1 + 4
    assert _learned(tmp_path / "fork")[:3] == _learned(src)
