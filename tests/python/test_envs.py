"""The learning environment from Python: Gymnasium conformance, seeding, symmetry maps,
batched stepping, auto-reset, bad actions, and the ecosystem (stable-baselines3)."""
import subprocess
import sys

import numpy as np
import pytest

import cpgwalk
from cpgwalk import envs

gym = pytest.importorskip("gymnasium")


def test_layout_blocks_tile_the_vectors():
    for blocks, size in ((envs.OBSERVATION_BLOCKS, envs.OBSERVATION_SIZE), (envs.ACTION_BLOCKS, envs.ACTION_SIZE)):
        offset = 0
        for b in blocks:
            assert b["offset"] == offset, b["name"]
            offset += b["size"]
        assert offset == size


def test_symmetry_maps_are_involutions():
    rng = np.random.default_rng(0)
    for s in envs.SYMMETRIES:
        src, sign = np.array(s["obs_source"]), np.array(s["obs_sign"])
        x = rng.normal(size=envs.OBSERVATION_SIZE)
        fx = sign * x[src]
        np.testing.assert_array_equal(sign * fx[src], x)
        src, sign = np.array(s["act_source"]), np.array(s["act_sign"])
        a = rng.normal(size=envs.ACTION_SIZE)
        ga = sign * a[src]
        np.testing.assert_array_equal(sign * ga[src], a)


@pytest.mark.parametrize("letter", ["a", "b", "c", "d"])
def test_registered_envs_pass_the_gymnasium_checker(letter):
    from gymnasium.utils.env_checker import check_env
    env = gym.make(envs.ENV_IDS[letter])
    check_env(env.unwrapped, skip_render_check=True)


def test_same_seed_same_episode_different_seed_different_terrain():
    def rollout(seed):
        env = envs.ComanEnv("b")
        obs, _ = env.reset(seed=seed)
        traj = [obs]
        rng = np.random.default_rng(1)
        for _ in range(30):
            obs, *_ = env.step(rng.uniform(-0.2, 0.2, envs.ACTION_SIZE).astype(np.float32))
            traj.append(obs)
        return np.array(traj)
    np.testing.assert_array_equal(rollout(5), rollout(5))
    assert not np.array_equal(rollout(5), rollout(6))


def test_vector_env_steps_threads_and_auto_resets():
    vec = envs.ComanVectorEnv("a", num_envs=3, num_threads=2, max_episode_s=0.2)
    obs, _ = vec.reset(seed=3)
    assert obs.shape == (3, envs.OBSERVATION_SIZE)
    ended = 0
    for _ in range(10):
        obs, rew, term, trunc, info = vec.step(np.zeros((3, envs.ACTION_SIZE), np.float32))
        assert np.all(np.isfinite(obs)) and np.all(np.isfinite(rew))
        if trunc.any():
            ended += int(trunc.sum())
            assert info["_final_obs"][trunc].all()
            np.testing.assert_allclose(info["episode_seconds"][trunc], 0.2, atol=1e-6)
    assert ended == 3  # 10 steps of 20 ms: every env hit the 0.2 s limit once


def test_bad_actions_raise_clear_errors():
    e = envs.BatchedEnv("a", 2, 1, 0)
    e.reset(0)
    with pytest.raises(ValueError, match=r"shape \(2, 32\)"):
        e.step(np.zeros((2, 5), np.float32))
    bad = np.zeros((2, envs.ACTION_SIZE), np.float32)
    bad[1, 4] = np.nan
    with pytest.raises(ValueError, match=r"actions\[1, 4\] is not finite"):
        e.step(bad)
    with pytest.raises(ValueError, match="scenario"):
        envs.BatchedEnv("z", 1, 1, 0)


def test_baseline_policy_is_the_zero_action_and_walks_to_objectives():
    e = envs.BatchedEnv("a", 1, 1, 2)
    obs = e.reset(2)
    policy = envs.BaselinePolicy()
    start = np.hypot(*(np.array(e.objective(0)[:2]) - e.robot_xy_yaw(0)[:2]))
    total = 0.0
    for _ in range(500):  # 10 s
        r = e.step(policy(obs))
        obs = r.observations
        total += r.rewards[0]
        assert not r.terminated[0]
    now = np.hypot(*(np.array(e.objective(0)[:2]) - e.robot_xy_yaw(0)[:2]))
    assert total > 0.0 and (now < start or r.conquered[0] > 0)


@pytest.mark.slow
def test_stable_baselines3_ppo_trains_on_it():
    sb3 = pytest.importorskip("stable_baselines3")
    import torch
    torch.set_num_threads(1)
    env = gym.make(envs.ENV_IDS["a"], max_episode_s=5.0)
    model = sb3.PPO("MlpPolicy", env, n_steps=256, batch_size=64, n_epochs=1, seed=0, verbose=0, device="cpu")
    model.learn(total_timesteps=1024)
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert action.shape == (envs.ACTION_SIZE,)


def test_make_vec_gives_the_cpp_vector_env():
    vec = gym.make_vec(envs.ENV_IDS["a"], num_envs=2, num_threads=2)
    assert isinstance(vec, envs.ComanVectorEnv) and vec.num_envs == 2
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, envs.OBSERVATION_SIZE)


def test_import_cpgwalk_alone_registers_the_gymnasium_ids():
    # A fresh interpreter: this test session has imported cpgwalk.envs already.
    code = ("import cpgwalk, gymnasium, sys; env = gymnasium.make('cpgwalk/Coman-Flat-v0'); "
            "obs, _ = env.reset(seed=0); print(obs.shape, 'cpgwalk.envs' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["(100,)", "True"]


def test_gym_envs_check_actions_seeds_and_closing():
    env = gym.make(envs.ENV_IDS["a"])
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action: expected shape \(32,\), got \(31,\)"):
        env.step(np.zeros(31, np.float32))
    with pytest.raises(ValueError, match=r"seed = 1208925819614629174706176 is outside \[0, 2\*\*64 - 1\]"):
        env.reset(seed=2 ** 80)
    with pytest.raises(ValueError, match=r"seed = -1 is outside"):
        env.reset(seed=-1)
    env.close()
    with pytest.raises(RuntimeError, match="the environment is closed"):
        env.step(np.zeros(32, np.float32))
    vec = gym.make_vec(envs.ENV_IDS["a"], num_envs=2)
    vec.reset(seed=0)
    vec.close()
    with pytest.raises(RuntimeError, match="the environment is closed"):
        vec.step(np.zeros((2, 32), np.float32))
    with pytest.raises(TypeError, match="unknown keyword.*push_forse_n"):
        gym.make(envs.ENV_IDS["a"], push_forse_n=300)


def test_a_mixed_batch_runs_each_env_as_its_own_scenario_and_force():
    """Env i of a batch given lists runs scenario[i] with push_force_n[i], exactly as env i
    of a batch with that one scenario and force does (same seed + i)."""
    rng = np.random.default_rng(5)
    actions = rng.uniform(-0.2, 0.2, (60, 3, envs.ACTION_SIZE)).astype(np.float32)

    def run(scenario, force):
        env = envs.BatchedEnv(scenario, 3, 2, 11, push_force_n=force, push_interval_s=0.5)
        obs = [env.reset(11)]
        for a in actions:
            obs.append(env.step(a).observations)
        return np.stack(obs)

    mixed = run(["a", "b", "a"], [0.0, 0.0, 300.0])
    np.testing.assert_array_equal(mixed[:, 0], run("a", 0.0)[:, 0])
    np.testing.assert_array_equal(mixed[:, 1], run("b", 0.0)[:, 1])
    np.testing.assert_array_equal(mixed[:, 2], run("a", 300.0)[:, 2])
    assert not np.array_equal(mixed[:, 2], run("a", 0.0)[:, 2])  # the pushes did land
    with pytest.raises(ValueError, match=r"scenario: a list needs one entry per env \(num_envs = 3\), got 2"):
        envs.BatchedEnv(["a", "b"], 3, 1, 0)
    with pytest.raises(ValueError, match=r"unknown scenario"):
        envs.BatchedEnv(["a", "q", "a"], 3, 1, 0)
    with pytest.raises(TypeError, match=r"scenario\[1\]: expected a scenario name"):
        envs.BatchedEnv(["a", 2, "a"], 3, 1, 0)
    with pytest.raises(ValueError, match=r"push_force_n\[1\]"):
        envs.BatchedEnv("a", 3, 1, 0, push_force_n=[0.0, float("nan"), 0.0])
