"""`cpgwalk bench --soak`: a long run of the learning environments, to find what short
tests miss. Env steps over all four scenarios in rounds (each round a new BatchedEnv, so
worlds are built and destroyed again and again), with pushes and observation noise and
small seeded Gaussian residual actions. Counted, never asserted: episodes, falls by reason,
diverged worlds, non-finite values reaching the observations or rewards, exceptions, the
resident memory (VmRSS) at the start, after the first round and at the end, the peak
(VmHWM), and the wall time."""
from __future__ import annotations

import math
import sys
import time
from typing import Optional

import numpy as np

from ..envs import FALL_REASONS, BatchedEnv
from ..envs.registry import SCENARIO_LETTERS
from ..progress import ProgressBar

DIVERGED = "simulation diverged"


def proc_status_kb(field: str) -> int:
    """A memory field of /proc/self/status (VmRSS, VmHWM, ...), in kB."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return -1


def soak(steps: int = 1_000_000, num_envs: int = 8, threads: int = 2, force_n: float = 300.0,
         noise: float = 0.1, seed: int = 0, action_std: float = 0.1, cap_s: float = 120.0,
         round_steps: int = 50_000, progress: bool = True, stream=None) -> dict:
    """`steps` env steps (summed over envs), scenarios a, b, c, d in turn, `round_steps`
    env steps per round (fewer if needed so that every scenario gets a round)."""
    if steps < 1 or num_envs < 1 or threads < 1:
        raise ValueError("--soak-steps, envs and threads must be >= 1")
    if not (math.isfinite(action_std) and action_std >= 0):
        raise ValueError(f"action std must be finite and >= 0, got {action_std}")
    stream = stream or sys.stderr
    scenarios = list(SCENARIO_LETTERS)
    per_round = max(num_envs, min(round_steps, math.ceil(steps / len(scenarios))))
    rng = np.random.default_rng(seed)
    rss_start = proc_status_kb("VmRSS")
    t0 = time.perf_counter()
    done_steps = 0
    rounds = 0
    sim_s = 0.0
    episodes = capped = 0
    falls: dict[str, int] = {}
    per_scenario = {s: {"env_steps": 0, "episodes": 0, "falls": 0, "diverged": 0} for s in scenarios}
    nonfinite_obs_rows = nonfinite_obs_values = nonfinite_rewards = 0
    errors: list[str] = []
    rss_after_first: Optional[int] = None
    rss_per_cycle: list[float] = []  # MB after every round of all four scenarios
    bar = ProgressBar(steps, stream=stream, unit="env steps") if progress else None
    next_bar = 0
    period = 0.02
    while done_steps < steps:
        scenario = scenarios[rounds % len(scenarios)]
        round_seed = seed * 1_000_003 + rounds
        this_round = min(per_round, steps - done_steps)
        n = min(num_envs, this_round)
        try:
            env = BatchedEnv(scenario, n, min(threads, n), round_seed, max_episode_s=cap_s,
                             push_force_n=force_n, observation_noise=noise)
            period = env.control_period_s
            obs = env.reset(round_seed)
            bad = ~np.isfinite(obs)
            nonfinite_obs_values += int(bad.sum())
            nonfinite_obs_rows += int(bad.any(axis=1).sum())
            for _ in range(math.ceil(this_round / n)):
                actions = np.clip(rng.normal(0.0, action_std, (n, env.action_size)), -1.0, 1.0).astype(np.float32)
                r = env.step(actions)
                ended = r.terminated | r.truncated
                # What the policy would see: the next observations, and the last one of
                # an episode that ended.
                bad = ~np.isfinite(r.observations)
                bad_final = ~np.isfinite(r.final_observations[ended])
                nonfinite_obs_values += int(bad.sum()) + int(bad_final.sum())
                nonfinite_obs_rows += int(bad.any(axis=1).sum()) + int(bad_final.any(axis=1).sum())
                nonfinite_rewards += int((~np.isfinite(r.rewards)).sum())
                for i in np.flatnonzero(ended):
                    episodes += 1
                    per_scenario[scenario]["episodes"] += 1
                    if r.terminated[i]:
                        reason = FALL_REASONS[int(r.fall_reasons[i])]
                        falls[reason] = falls.get(reason, 0) + 1
                        per_scenario[scenario]["falls"] += 1
                        if reason == DIVERGED:
                            per_scenario[scenario]["diverged"] += 1
                    else:
                        capped += 1
                done_steps += n
                sim_s += n * period
                per_scenario[scenario]["env_steps"] += n
                if bar and done_steps >= next_bar:
                    bar.update(min(done_steps, steps), episodes=episodes, falls=sum(falls.values()))
                    next_bar = done_steps + max(steps // (200 if bar.tty else 20), 1)
            del env
        except Exception as e:  # counted, not raised: the soak reports what went wrong
            errors.append(f"round {rounds} ({scenario}): {type(e).__name__}: {e}")
            if len(errors) > 20:
                break
        rounds += 1
        if rss_after_first is None:
            rss_after_first = proc_status_kb("VmRSS")
        if rounds % len(scenarios) == 0:
            rss_per_cycle.append(round(proc_status_kb("VmRSS") / 1024, 1))
    wall = time.perf_counter() - t0
    if bar:
        bar.update(min(done_steps, steps), episodes=episodes, falls=sum(falls.values()))
        bar.close()
    rss_end = proc_status_kb("VmRSS")
    return {
        "settings": {"steps": steps, "num_envs": num_envs, "threads": threads, "push_force_n": force_n,
                     "observation_noise": noise, "seed": seed, "action_std": action_std, "cap_s": cap_s,
                     "env_steps_per_round": per_round, "scenarios": scenarios},
        "env_steps": done_steps, "rounds": rounds, "sim_s": sim_s,
        "episodes": episodes, "capped": capped, "falls": dict(sorted(falls.items())),
        "diverged": falls.get(DIVERGED, 0), "per_scenario": per_scenario,
        "nonfinite_observation_rows": nonfinite_obs_rows, "nonfinite_observation_values": nonfinite_obs_values,
        "nonfinite_rewards": nonfinite_rewards, "errors": len(errors), "error_messages": errors[:5],
        "rss_mb_start": rss_start / 1024, "rss_mb_after_first_round": (rss_after_first or -1) / 1024,
        "rss_mb_end": rss_end / 1024, "rss_mb_after_each_cycle": rss_per_cycle, "rss_mb_peak": proc_status_kb("VmHWM") / 1024,
        "wall_s": wall, "env_steps_per_s": done_steps / max(wall, 1e-9),
    }


def format_soak(r: dict) -> str:
    s = r["settings"]
    lines = [
        f"soak: {r['env_steps']:,} env steps ({r['sim_s']:,.0f} simulated s) in {r['rounds']} rounds over "
        f"scenarios {' '.join(s['scenarios'])}, {s['num_envs']} envs on {s['threads']} threads, "
        f"pushes {s['push_force_n']:g} N, noise ±{100 * s['observation_noise']:g} %, "
        f"residuals N(0, {s['action_std']:g}²), cap {s['cap_s']:g} s",
        f"episodes {r['episodes']:,}  capped {r['capped']:,}  falls {sum(r['falls'].values()):,}  "
        f"diverged {r['diverged']}",
    ]
    for reason, count in r["falls"].items():
        lines.append(f"  fall: {reason}: {count:,}")
    for sc, v in r["per_scenario"].items():
        lines.append(f"  scenario {sc}: {v['env_steps']:,} steps, {v['episodes']:,} episodes, "
                     f"{v['falls']:,} falls, {v['diverged']} diverged")
    lines += [
        f"non-finite observations: {r['nonfinite_observation_rows']} rows ({r['nonfinite_observation_values']} values); "
        f"non-finite rewards: {r['nonfinite_rewards']}; exceptions: {r['errors']}",
        f"resident memory: start {r['rss_mb_start']:.1f} MB, after the first round {r['rss_mb_after_first_round']:.1f} MB, "
        f"end {r['rss_mb_end']:.1f} MB, peak {r['rss_mb_peak']:.1f} MB; after each cycle of a-d (MB): "
        + " ".join(f"{x:.1f}" for x in r["rss_mb_after_each_cycle"]),
        f"wall time {r['wall_s']:.1f} s ({r['env_steps_per_s']:,.0f} env steps/s)",
    ]
    lines += [f"  error: {m}" for m in r["error_messages"]]
    return "\n".join(lines)
