"""`cpgwalk bench`: physics throughput per core, thread scaling, memory per world, the walk
engine alone and the whole controller loop, the same physics measurement with PyBullet
on the project's own URDF, the learning environment's steps/s (1 env; N envs on 1 and 2
threads), and end-to-end training throughput (rollouts and PPO updates) of our trainer
against stable-baselines3 PPO on the same environment. Figures, never assertions.
`--soak` runs the long soak instead (soak.py)."""
from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from .. import DEFAULT_SOLVER_ITERATIONS, DEFAULT_TIME_STEP_S, NOMINAL_POSE_RAD, World, _core, coman_urdf
from ..envs.registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS, PRE_PRESET_PHYSICS, SCENARIO_LETTERS


def physics(seconds: float) -> dict:
    """Steps/s for standing and for joints tracking moving targets; 1 and 2 threads."""
    out = {}
    for name, moving in (("standing", False), ("moving_targets", True)):
        one = _core.bench_physics("a", coman_urdf(), seconds, moving, 1)
        two = _core.bench_physics("a", coman_urdf(), seconds, moving, 2)
        out[name] = {
            "steps_per_s_1_thread": one["steps_per_s"],
            "real_time_factor_1_thread": one["real_time_factor"],
            "steps_per_s_2_threads": two["steps_per_s"],
            "scaling_efficiency_1_to_2": two["steps_per_s"] / (2.0 * one["steps_per_s"]),
            "min_base_height_m": min(one["min_base_height_m"], two["min_base_height_m"]),
        }
    out["per_scenario_standing_steps_per_s"] = {
        s: _core.bench_physics(s, coman_urdf(), seconds / 2, False, 1)["steps_per_s"]
        for s in SCENARIO_LETTERS
    }
    return out


def engine_and_controller(seconds: float) -> dict:
    """The walk engine alone (ns per update, COM fits cold/warm) and WalkController.step
    (engine + 2 physics steps) on scenario a, both walking forward at 0.2 m/s."""
    # The engine alone is cheap: walk it at least 20 s (67 steps), so that the first, cold
    # fits and the command filter's ramp do not dominate the means.
    eng = _core.bench_engine(sim_seconds=max(seconds, 20.0))
    ctl = _core.bench_controller("a", coman_urdf(), seconds)
    return {"engine": eng, "controller": ctl}


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def memory_per_world(scenario: str, count: int = 20) -> float:
    """Resident memory (MB) added per world, measured in a fresh interpreter."""
    code = (
        "import cpgwalk, cpgwalk.bench.benchmarks as b\n"
        f"w0 = cpgwalk.World({scenario!r}, 0); w0.step(10)\n"
        "r0 = b._rss_bytes()\n"
        f"ws = [cpgwalk.World({scenario!r}, i) for i in range({count})]\n"
        "[w.step(10) for w in ws]\n"
        f"print((b._rss_bytes() - r0) / {count} / 1e6)\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(res.stdout.strip())


class _quiet_stdout:
    """PyBullet's URDF loader prints from C: silence file descriptor 1 around it."""

    def __enter__(self):
        sys.stdout.flush()
        self._saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)

    def __exit__(self, *exc):
        os.dup2(self._saved, 1)
        os.close(self._saved)


def pybullet_steps_per_s(seconds: float, time_step_s: float, iterations: int) -> dict | None:
    """PyBullet loading our URDF, POSITION_CONTROL on the 23 joints, flat ground."""
    try:
        import pybullet as p
    except ImportError:
        return None
    cid = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        p.setTimeStep(time_step_s, physicsClientId=cid)
        p.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=cid)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        p.createMultiBody(0, plane, physicsClientId=cid)
        start = World("a", 0).base_state()["position_m"]
        with _quiet_stdout():
            robot = p.loadURDF(coman_urdf(), start.tolist(), flags=p.URDF_MERGE_FIXED_LINKS,
                               physicsClientId=cid)
        index = {p.getJointInfo(robot, j, physicsClientId=cid)[1].decode(): j
                 for j in range(p.getNumJoints(robot, physicsClientId=cid))}
        joints = [index[n] for n in _core.JOINT_NAMES]
        for j, q in zip(joints, NOMINAL_POSE_RAD):
            p.resetJointState(robot, j, q, physicsClientId=cid)
        efforts = [p.getJointInfo(robot, j, physicsClientId=cid)[10] for j in joints]
        p.setJointMotorControlArray(robot, joints, p.POSITION_CONTROL,
                                    targetPositions=list(NOMINAL_POSE_RAD), forces=efforts,
                                    positionGains=[40.0 * time_step_s] * len(joints),
                                    physicsClientId=cid)
        n = int(round(seconds / time_step_s))
        t0 = time.perf_counter()
        for _ in range(n):
            p.stepSimulation(physicsClientId=cid)
        wall = time.perf_counter() - t0
        z = p.getBasePositionAndOrientation(robot, physicsClientId=cid)[0][2]
        return {"steps_per_s": n / wall, "real_time_factor": n * time_step_s / wall,
                "time_step_s": time_step_s, "solver_iterations": iterations,
                "base_height_end_m": z, "version": getattr(p, "__version__", "3.2.7")}
    finally:
        p.disconnect(cid)


def _recipe_samples_per_s(preset: str, updates: int, threads: int = 2, rollout: str = "python",
                          steps_per_env: int | None = None, ray_workers: int = 0) -> dict:
    """Our Trainer on the shipped policy's recipe (the config saved in the shipped policy
    file: 8 envs x 1,024 steps, 5 epochs x 4 minibatches, [128, 128]), one warm-up update,
    then `updates` timed ones, with the envs on `threads` C++ threads and torch on 1, the
    policy acting in torch (`rollout` python) or in the C++ env (cpp). `ray_workers` > 0:
    the envs split over that many workers of a one-machine Ray cluster started here
    (`--ray local --workers W`), `threads` env threads each; the cluster's start-up is not
    in the figure. `steps_per_env` shortens the rollout (a quick check;
    the figure is then not the recipe's)."""
    import dataclasses
    import tempfile

    from ..paths import SHIPPED_POLICY
    from ..rl.policy_file import LoadedPolicy
    cfg = dataclasses.replace(LoadedPolicy(SHIPPED_POLICY).config, num_threads=threads, physics_preset=preset,
                              tensorboard=False, checkpoint_every=1_000_000, rollout=rollout)
    if ray_workers:
        cfg = dataclasses.replace(cfg, ray="local", workers=ray_workers)
    if steps_per_env is not None:
        cfg = dataclasses.replace(cfg, steps_per_env=steps_per_env, minibatches=1)
    from ..rl.distributed import make_trainer
    with tempfile.TemporaryDirectory() as tmp:
        trainer = make_trainer(cfg, Path(tmp) / "run", quiet=True)
        trainer.n_updates = 1 + updates
        trainer.run()
        # The trainer's own clock per update (rollout, update, log): the timed updates are
        # all but the first, whose wall time holds the warm-up.
        with open(Path(tmp) / "run" / "progress.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
        wall = float(rows[-1]["wall_s"]) - float(rows[0]["wall_s"])
    samples = updates * cfg.batch_size
    return {"preset": preset, "rollout": rollout, "batch": cfg.batch_size, "updates": updates,
            "env_threads": threads, "torch_threads": 1, "ray_workers": ray_workers, "wall_s": wall,
            "samples_per_s": samples / wall}


def _learning_env_steps_per_s(preset: str, n: int, threads: int, seconds: float,
                              scenario: str = "b") -> tuple[float, float]:
    """Env steps per wall second of n envs on `threads` threads with zero residuals (the
    baseline), stepped through the Python binding: what training could reach at most; and
    the control period (s), which turns it into simulated seconds."""
    from ..envs import BatchedEnv
    env = BatchedEnv(scenario, n, threads, 0, physics_preset=preset)
    env.reset(0)
    actions = np.zeros((n, env.action_size), np.float32)
    steps = max(int(round(seconds / env.control_period_s)), 1)
    env.step(actions)  # first-step costs out of the timing
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(actions)
    return n * steps / (time.perf_counter() - t0), env.control_period_s


def rollout_paths(preset: str, seconds: float, updates: int, steps_per_env: int | None = None,
                  ray_workers: int = 0) -> dict:
    """The two rollout paths side by side in one run (issue 27): the env-only ceiling (8
    envs, 2 threads, zero residuals) and training samples/s of the shipped recipe on 2
    cores with the policy acting in torch (python) and in the C++ env (cpp), each against
    the ceiling, and cpp over python; with `ray_workers`, both paths again on that many
    local Ray workers of one env thread each (keys python_ray, cpp_ray). Take the figures
    on an idle machine."""
    ceiling, _ = _learning_env_steps_per_s(preset, 8, 2, seconds)
    out: dict = {"preset": preset, "ceiling_env_steps_per_s_8_envs_2_threads": ceiling,
                 "ceiling_seconds": seconds}
    for key, path, workers in rollout_path_runs(ray_workers):
        r = _recipe_samples_per_s(preset, updates, 1 if workers else 2, rollout=path,
                                  steps_per_env=steps_per_env, ray_workers=workers)
        out[key] = dict(r, fraction_of_ceiling=r["samples_per_s"] / ceiling)
    out["ratio_cpp_to_python"] = out["cpp"]["samples_per_s"] / out["python"]["samples_per_s"]
    if ray_workers:
        out["ratio_cpp_ray_to_python_ray"] = out["cpp_ray"]["samples_per_s"] / out["python_ray"]["samples_per_s"]
    return out


def rollout_path_runs(ray_workers: int) -> list[tuple[str, str, int]]:
    """(result key, rollout path, Ray workers) of each training figure of rollout_paths."""
    runs = [("python", "python", 0), ("cpp", "cpp", 0)]
    if ray_workers:
        runs += [("python_ray", "python", ray_workers), ("cpp_ray", "cpp", ray_workers)]
    return runs


def format_rollout_paths(r: dict) -> str:
    lines = [f"physics {r['preset']}: env-only ceiling, 8 envs on 2 threads, zero residuals: "
             f"{r['ceiling_env_steps_per_s_8_envs_2_threads']:8.0f} env steps/s"]
    for key, path, workers in rollout_path_runs(r.get("python_ray", {}).get("ray_workers", 0)):
        v = r[key]
        where = f"{workers} Ray workers x {v['env_threads']} env thread" if workers else f"env threads {v['env_threads']}"
        lines.append(f"training, rollout {path:6s}{' on Ray' if workers else '       '}: {v['samples_per_s']:8.0f} "
                     f"samples/s ({100 * v['fraction_of_ceiling']:.0f}% of the ceiling; {v['updates']} updates of "
                     f"{v['batch']}, {where}, torch threads {v['torch_threads']})")
    lines.append(f"cpp / python: {r['ratio_cpp_to_python']:.2f}x")
    if "ratio_cpp_ray_to_python_ray" in r:
        lines.append(f"cpp / python on Ray: {r['ratio_cpp_ray_to_python_ray']:.2f}x")
    return "\n".join(lines)


def compare_presets(presets: list[str], seconds: float, train_updates: int = 3) -> dict:
    """The physics presets side by side, each figure measured for every preset in turn
    within this one call (so a change of machine load hits them alike): standing physics
    steps/s on one core, the learning env's simulated s per wall s (1 env on 1 thread;
    8 envs on 2 threads), and end-to-end training samples/s on 2 cores with the shipped
    recipe. `ratio` is each figure of the last preset over the first."""
    from ..envs import BatchedEnv
    for p in presets:
        if p not in PHYSICS_PRESETS:
            raise ValueError(f"unknown physics preset '{p}' (accepted: {', '.join(PHYSICS_PRESETS)})")

    def learning_env(preset: str, n: int, threads: int) -> float:
        env = BatchedEnv("b", n, threads, 0, physics_preset=preset)
        env.reset(0)
        actions = np.zeros((n, env.action_size), np.float32)
        steps = max(int(round(seconds / env.control_period_s)), 1)
        env.step(actions)
        t0 = time.perf_counter()
        for _ in range(steps):
            env.step(actions)
        return n * steps * env.control_period_s / (time.perf_counter() - t0)

    out: dict = {"presets": list(presets), "seconds_per_measurement": seconds}
    figures = {
        "physics_standing_steps_per_s_1_core":
            lambda p: _core.bench_physics("a", coman_urdf(), seconds, False, 1, physics_preset=p)["steps_per_s"],
        "learning_env_sim_s_per_wall_s_1_env": lambda p: learning_env(p, 1, 1),
        "learning_env_sim_s_per_wall_s_8_envs_2_threads": lambda p: learning_env(p, 8, 2),
    }
    if train_updates > 0:
        figures["training_samples_per_s_2_cores"] = lambda p: _recipe_samples_per_s(p, train_updates)["samples_per_s"]
    for name, measure in figures.items():
        out[name] = {p: measure(p) for p in presets}
        out[name]["ratio"] = out[name][presets[-1]] / out[name][presets[0]]
    out["learning_env_sim_s_per_wall_s_per_core_8_envs"] = {
        p: out["learning_env_sim_s_per_wall_s_8_envs_2_threads"][p] / 2 for p in presets}
    # Steps of different time steps are not comparable: the standing figure in simulated time.
    out["physics_standing_sim_s_per_wall_s_1_core"] = {
        p: out["physics_standing_steps_per_s_1_core"][p] * _core.physics_settings(p)["time_step_s"] for p in presets}
    out["physics_standing_sim_s_per_wall_s_1_core"]["ratio"] = (
        out["physics_standing_sim_s_per_wall_s_1_core"][presets[-1]]
        / out["physics_standing_sim_s_per_wall_s_1_core"][presets[0]])
    return out


def env_throughput(seconds: float, num_envs: int = 8, scenario: str = "b") -> dict:
    """BatchedEnv.step through the Python binding, baseline (zero) actions, `seconds` of
    simulated time per env: 1 env on 1 thread, `num_envs` envs on 1 and on 2 threads."""
    def measure(n: int, threads: int) -> dict:
        rate, period_s = _learning_env_steps_per_s(DEFAULT_PHYSICS_PRESET, n, threads, seconds, scenario)
        return {"envs": n, "threads": threads, "env_steps_per_s": rate, "sim_s_per_wall_s": rate * period_s}

    one = measure(1, 1)
    n1 = measure(num_envs, 1)
    n2 = measure(num_envs, 2)
    return {"scenario": scenario, "actions": "zero residuals (the baseline)", "one_env": one,
            f"{num_envs}_envs_1_thread": n1, f"{num_envs}_envs_2_threads": n2,
            "scaling_efficiency_1_to_2": n2["env_steps_per_s"] / (2.0 * n1["env_steps_per_s"])}


MIN_TRAIN_SECONDS = 1.0
TRAIN_BENCH = {"scenario": "b", "num_envs": 8, "steps_per_env": 64, "epochs": 10, "minibatches": 8,
               "hidden": [64, 64]}


def _ours_samples_per_s(seconds: float, threads: int, algorithm: str) -> dict:
    """Our Trainer: one update to warm up, then as many as fit in about `seconds`, timed
    around Trainer.run (rollouts, PPO updates, normalizer, logging)."""
    import tempfile

    from ..rl.config import TrainConfig
    from ..rl.trainer import Trainer
    b = TRAIN_BENCH
    batch = b["num_envs"] * b["steps_per_env"]
    with tempfile.TemporaryDirectory() as tmp:
        cfg = TrainConfig(scenario=b["scenario"], algorithm=algorithm, num_envs=b["num_envs"],
                          num_threads=threads, steps_per_env=b["steps_per_env"], epochs=b["epochs"],
                          minibatches=b["minibatches"], hidden=list(b["hidden"]), total_steps=batch,
                          checkpoint_every=1_000_000, tensorboard=False)
        trainer = Trainer(cfg, Path(tmp) / "run", quiet=True)
        t0 = time.perf_counter()
        trainer.n_updates = 1
        trainer.run()
        warm = time.perf_counter() - t0
        updates = max(1, int(round(seconds / warm)))
        trainer.n_updates = 1 + updates
        t0 = time.perf_counter()
        trainer.run()
        wall = time.perf_counter() - t0
    return {"algorithm": algorithm, "env_threads": threads, "torch_threads": 1, "updates": updates,
            "samples": updates * batch, "wall_s": wall, "samples_per_s": updates * batch / wall}


def _sb3_samples_per_s(seconds: float, torch_threads: int) -> dict | str:
    """stable-baselines3 PPO, DummyVecEnv of the registered Gymnasium env, same batch,
    epochs, minibatch size, network, initial log std and PPO constants."""
    try:
        import stable_baselines3 as sb3
        from stable_baselines3.common.env_util import make_vec_env
        from stable_baselines3.common.vec_env import DummyVecEnv
    except ImportError:
        return "stable-baselines3 not installed (pip install 'cpgwalk[test]')"
    import torch

    from ..envs import ENV_IDS
    b = TRAIN_BENCH
    batch = b["num_envs"] * b["steps_per_env"]
    saved = torch.get_num_threads()
    torch.set_num_threads(torch_threads)
    try:
        venv = make_vec_env(ENV_IDS[b["scenario"]], n_envs=b["num_envs"], seed=0, vec_env_cls=DummyVecEnv)
        model = sb3.PPO("MlpPolicy", venv, n_steps=b["steps_per_env"], batch_size=batch // b["minibatches"],
                        n_epochs=b["epochs"], learning_rate=3e-4, gamma=0.99, gae_lambda=0.95, clip_range=0.2,
                        ent_coef=0.0, vf_coef=0.5, max_grad_norm=0.5, device="cpu", seed=0, verbose=0,
                        policy_kwargs={"net_arch": {"pi": list(b["hidden"]), "vf": list(b["hidden"])},
                                       "activation_fn": torch.nn.Tanh, "log_std_init": -1.0})
        t0 = time.perf_counter()
        model.learn(batch)
        warm = time.perf_counter() - t0
        updates = max(1, int(round(seconds / warm)))
        t0 = time.perf_counter()
        model.learn(updates * batch, reset_num_timesteps=False)
        wall = time.perf_counter() - t0
        venv.close()
    finally:
        torch.set_num_threads(saved)
    return {"algorithm": "ppo", "version": sb3.__version__, "vec_env": "DummyVecEnv", "env_threads": 1,
            "torch_threads": torch_threads, "updates": updates, "samples": updates * batch, "wall_s": wall,
            "samples_per_s": updates * batch / wall}


def training_throughput(seconds: float, with_sb3: bool = True) -> dict:
    """Samples/s end to end: ours (PPO and PPO+PSL; envs on 1 and 2 C++ threads, torch on
    1) against SB3 PPO (DummyVecEnv steps the envs one after another; torch on 1 and 2
    threads), with the ratios ours/SB3 at the same core count."""
    out: dict = {"settings": dict(TRAIN_BENCH, batch=TRAIN_BENCH["num_envs"] * TRAIN_BENCH["steps_per_env"],
                                  minibatch=TRAIN_BENCH["num_envs"] * TRAIN_BENCH["steps_per_env"]
                                  // TRAIN_BENCH["minibatches"], seconds_per_measurement=seconds)}
    out["ours_ppo_1_core"] = _ours_samples_per_s(seconds, 1, "ppo")
    out["ours_ppo_2_cores"] = _ours_samples_per_s(seconds, 2, "ppo")
    out["ours_ppo_psl_1_core"] = _ours_samples_per_s(seconds, 1, "ppo+psl")
    if with_sb3:
        one = _sb3_samples_per_s(seconds, 1)
        out["sb3_ppo_1_core"] = one
        if isinstance(one, dict):
            two = _sb3_samples_per_s(seconds, 2)
            out["sb3_ppo_2_cores"] = two
            out["ratio_ours_to_sb3_1_core"] = out["ours_ppo_1_core"]["samples_per_s"] / one["samples_per_s"]
            out["ratio_ours_to_sb3_2_cores"] = out["ours_ppo_2_cores"]["samples_per_s"] / two["samples_per_s"]
            # DummyVecEnv cannot use a second core for the envs; compare with SB3's better setting too.
            best = max(one["samples_per_s"], two["samples_per_s"])
            out["ratio_ours_2_cores_to_sb3_best"] = out["ours_ppo_2_cores"]["samples_per_s"] / best
    return out


def mujoco_reference(seconds: float) -> dict | str:
    """MuJoCo's Humanoid (27 DoF) on this machine, for scale: raw mj_step/s and the
    gymnasium Humanoid-v5 env with random actions. Optional (pip install mujoco)."""
    try:
        import gymnasium as gym
        import mujoco
        env = gym.make("Humanoid-v5")
    except Exception as e:  # noqa: BLE001  (not installed, or no MuJoCo envs)
        return f"not measured ({type(e).__name__}: {e}); pip install mujoco 'gymnasium[mujoco]'"
    env.reset(seed=0)
    model, data = env.unwrapped.model, env.unwrapped.data
    budget = max(seconds / 4, 0.5)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < budget:
        mujoco.mj_step(model, data)
        n += 1
    raw = n / (time.perf_counter() - t0)
    rng = np.random.default_rng(0)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < budget:
        *_, terminated, truncated, _ = env.step(rng.uniform(-0.4, 0.4, env.action_space.shape))
        n += 1
        if terminated or truncated:
            env.reset()
    steps = n / (time.perf_counter() - t0)
    dt = float(model.opt.timestep)
    return {"mujoco": mujoco.__version__, "raw_steps_per_s": raw, "raw_real_time_factor": raw * dt,
            "humanoid_v5_env_steps_per_s": steps,
            "humanoid_v5_sim_s_per_wall_s": steps * dt * env.unwrapped.frame_skip}


def run_benchmarks(seconds: float = 20.0, with_pybullet: bool = True, train_seconds: float | None = None,
                   with_sb3: bool = True, env_bench_envs: int = 8,
                   presets: list[str] | None = None, train_updates: int = 3) -> dict:
    presets = [PRE_PRESET_PHYSICS, DEFAULT_PHYSICS_PRESET] if presets is None else presets
    comparison = compare_presets(presets, seconds, train_updates) if len(presets) > 1 else None
    ours = physics(seconds)
    results = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                    "platform": platform.platform()},
        "settings": {"time_step_s": DEFAULT_TIME_STEP_S,
                     "solver_iterations": DEFAULT_SOLVER_ITERATIONS, "sim_seconds": seconds},
        "physics": ours,
        **engine_and_controller(seconds),
        "memory_mb_per_world": {s: memory_per_world(s) for s in SCENARIO_LETTERS},
        "learning_env": env_throughput(seconds, env_bench_envs),
    }
    # A training measurement needs a warm-up update and at least one timed one (about a
    # second each here): shorter requests (the quick --seconds 0.5 check) skip it.
    train_seconds = seconds / 2 if train_seconds is None else train_seconds
    if train_seconds >= MIN_TRAIN_SECONDS:
        results["training"] = training_throughput(train_seconds, with_sb3)
    else:
        results["training"] = (f"skipped: {train_seconds:g} s per measurement is under {MIN_TRAIN_SECONDS:g} s "
                               "(pass --train-seconds)")
    results["mujoco_reference"] = mujoco_reference(seconds)
    if comparison is not None:
        results["physics_presets"] = comparison
    if with_pybullet:
        same = pybullet_steps_per_s(seconds, DEFAULT_TIME_STEP_S, DEFAULT_SOLVER_ITERATIONS)
        usual = pybullet_steps_per_s(seconds, 1.0 / 240.0, 50)
        if same is None:
            results["pybullet"] = "not installed (pip install 'cpgwalk[bench]')"
        else:
            rtf = ours["standing"]["real_time_factor_1_thread"]
            results["pybullet"] = {
                "same_settings": same,
                "pybullet_defaults_240hz_50_iterations": usual,
                "rtf_ratio_same_settings": rtf / same["real_time_factor"],
                "rtf_ratio_vs_pybullet_defaults": rtf / usual["real_time_factor"],
            }
    return results


def format_table(r: dict) -> str:
    ph = r["physics"]
    lines = [f"time step {r['settings']['time_step_s']:.5f} s, "
             f"{r['settings']['solver_iterations']} solver iterations"]
    cmp_ = r.get("physics_presets")
    if cmp_:
        lines.append("physics presets side by side (" + " -> ".join(cmp_["presets"]) + "):")
        for k, v in cmp_.items():
            if isinstance(v, dict) and "ratio" in v:
                lines.append(f"  {k:48s} " + "  ".join(f"{p} {v[p]:9.1f}" for p in cmp_["presets"])
                             + f"  ratio {v['ratio']:.2f}x")
    for k in ("standing", "moving_targets"):
        v = ph[k]
        lines.append(f"{k:15s} {v['steps_per_s_1_thread']:9.0f} steps/s/core  "
                     f"RTF {v['real_time_factor_1_thread']:6.1f}x  2 threads "
                     f"{v['steps_per_s_2_threads']:9.0f} steps/s "
                     f"({100 * v['scaling_efficiency_1_to_2']:.0f}% scaling)")
    e, c = r["engine"], r["controller"]
    lines.append(f"walk engine alone {e['ns_per_update']:9.0f} ns/update (no step start "
                 f"{e['ns_per_other_update']:.0f} ns, step start {e['ns_per_step_start_update'] / 1e3:.0f} us)")
    lines.append(f"COM fit ({e['com_harmonics']} harmonics, {e['fit_samples']} samples): cold "
                 f"{e['fit_cold_us']:.0f} us ({e['fit_cold_iterations']:.1f} LM iterations), warm "
                 f"{e['fit_warm_us']:.0f} us ({e['fit_warm_iterations']:.1f} LM iterations)")
    lines.append(f"WalkController.step (engine + {c['physics_steps'] // max(c['steps'], 1)} physics steps) "
                 f"{c['steps_per_s']:9.0f} steps/s  RTF {c['real_time_factor']:6.1f}x  "
                 f"walked {c['distance_m']:.2f} m in {c['sim_s']:.1f} s")
    for s, mb in r["memory_mb_per_world"].items():
        lines.append(f"memory per world, scenario {s}: {mb:.2f} MB")
    if isinstance(r.get("pybullet"), dict):
        pb = r["pybullet"]
        lines.append(f"PyBullet same settings: {pb['same_settings']['steps_per_s']:.0f} steps/s, "
                     f"ours/PyBullet RTF {pb['rtf_ratio_same_settings']:.1f}x")
        lines.append("PyBullet 1/240 s, 50 iterations: "
                     f"{pb['pybullet_defaults_240hz_50_iterations']['steps_per_s']:.0f} steps/s, "
                     f"ours/PyBullet RTF {pb['rtf_ratio_vs_pybullet_defaults']:.1f}x")
    else:
        lines.append(f"PyBullet: {r.get('pybullet', 'skipped')}")
    mj = r.get("mujoco_reference")
    if isinstance(mj, dict):
        lines.append(f"MuJoCo {mj['mujoco']} Humanoid: {mj['raw_steps_per_s']:.0f} raw steps/s (RTF "
                     f"{mj['raw_real_time_factor']:.1f}x); Humanoid-v5 {mj['humanoid_v5_env_steps_per_s']:.0f} env steps/s")
    else:
        lines.append(f"MuJoCo: {mj}")
    le = r.get("learning_env")
    if le:
        for k, v in le.items():
            if isinstance(v, dict):
                lines.append(f"learning env ({le['scenario']}), {v['envs']} env(s) on {v['threads']} thread(s): "
                             f"{v['env_steps_per_s']:8.0f} env steps/s, {v['sim_s_per_wall_s']:6.1f} sim-s per wall-s")
        lines.append(f"learning env scaling 1 -> 2 threads: {100 * le['scaling_efficiency_1_to_2']:.0f}%")
    tr = r.get("training")
    if isinstance(tr, str):
        lines.append(f"training: {tr}")
    elif tr:
        for k, v in tr.items():
            if isinstance(v, dict) and "samples_per_s" in v:
                lines.append(f"training {k:22s} {v['samples_per_s']:7.0f} samples/s ({v['updates']} updates of "
                             f"{tr['settings']['batch']}, env threads {v['env_threads']}, torch threads "
                             f"{v['torch_threads']})")
            elif isinstance(v, str):
                lines.append(f"training {k}: {v}")
        for k in ("ratio_ours_to_sb3_1_core", "ratio_ours_to_sb3_2_cores", "ratio_ours_2_cores_to_sb3_best"):
            if k in tr:
                lines.append(f"{k}: {tr[k]:.2f}x")
    return "\n".join(lines)


if __name__ == "__main__":
    print(json.dumps(run_benchmarks(), indent=2))
