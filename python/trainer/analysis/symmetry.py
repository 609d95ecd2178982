"""`cpgwalk symmetry`: how symmetric a trained policy's behaviour is (the PSL study's
symmetry measures).

    cpgwalk symmetry POLICY.pt [POLICY.pt ...] --out F.json

Two measures per policy:
- action asymmetry: || mu(s) - g(mu(f(s))) || (L2 over the 32 actions) on the states of
  the policy's own deterministic walks on (b) (8 envs x --seconds, seed --seed, no
  observation noise, episodes restarted after falls); mean, and a 95 % interval over the
  8 envs' means (the samples of one env are correlated). Also on one fixed state set, the
  baseline's walks (zero actions) on the same terrain, the same for every policy.
- gait left/right asymmetry in a fixed walk: the policy's deterministic walk-to-objective
  episodes on flat ground (a), 8 envs x --gait-seconds, seed --seed, no noise; per swing
  foot, the engine steps' durations and lengths (the base's forward advance over the step,
  heading frame). The asymmetry index of a quantity is |L - R| / ((L + R) / 2) (unstable for
  lengths near zero: read it beside L - R). The
  baseline (zero actions) is measured the same way, for reference.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from ..envs import ACTION_SIZE, OBSERVATION_BLOCKS, BatchedEnv
from ..envs.shared_settings import seconds, seed
from ..settings import setting
from ..settings_flags import add_settings_flags, apply_defaults
# torch and the policy files (rl) are imported where a policy is run, so that the console
# parser, which declares this command's flags, does not load torch.

NUM_ENVS = 8


def collect_states(act, seconds: float, seed: int, scenario: str = "b") -> np.ndarray:
    env = BatchedEnv(scenario, NUM_ENVS, 2, seed)
    obs = env.reset(seed)
    steps = int(round(seconds / env.control_period_s))
    out = np.zeros((steps, NUM_ENVS, env.observation_size), np.float32)
    for t in range(steps):
        out[t] = obs
        obs = env.step(act(obs)).observations
    return out


def action_asymmetry(policy, states: np.ndarray, mirrors) -> dict:
    """|| mu(s) - g(mu(f(s))) || over the states, for a LoadedPolicy."""
    import torch
    T, N, O = states.shape
    flat = torch.as_tensor(states.reshape(T * N, O))
    with torch.no_grad():
        mean = torch.as_tensor(policy(flat.numpy()))
        per_mirror = []
        for m in mirrors:
            mirrored = torch.as_tensor(policy(m.f(flat).numpy()))
            per_mirror.append((mean - m.g(mirrored)).norm(dim=-1))
        d = torch.stack(per_mirror).mean(0).numpy().reshape(T, N)
    env_means = d.mean(0)
    half = 2.365 * env_means.std(ddof=1) / math.sqrt(N)  # Student t, 7 degrees of freedom
    return {"mean": float(d.mean()), "ci95": float(half), "median": float(np.median(d)),
            "action_norm": float(mean.norm(dim=-1).mean()), "samples": int(T * N)}


def gait_asymmetry(act, seconds: float, seed: int) -> dict:
    """Steps by swing foot in the policy's deterministic walks on flat ground (a): each
    engine step runs from one change of the support foot (observation block `support`) to
    the next; its length is the base's forward advance over it, in the heading frame."""
    env = BatchedEnv("a", NUM_ENVS, 2, seed)
    obs = env.reset(seed)
    support_col = next(b["offset"] for b in OBSERVATION_BLOCKS if b["name"] == "support")
    steps = int(round(seconds / env.control_period_s))
    dt = env.control_period_s
    start = [None] * NUM_ENVS  # (time, support sign, x, y, yaw) at the current step's start
    durations, lengths = {"right": [], "left": []}, {"right": [], "left": []}
    falls = 0
    for k in range(steps):
        step = env.step(act(obs))
        obs = step.observations
        for i in range(NUM_ENVS):
            if step.terminated[i] or step.truncated[i]:
                falls += int(step.terminated[i])
                start[i] = None
                continue
            sign = float(np.sign(obs[i, support_col]))
            x, y, yaw = env.robot_xy_yaw(i)
            if start[i] is None or sign != start[i][1]:
                if start[i] is not None and start[i][1] != 0.0 and sign != 0.0:
                    t0, s0, x0, y0, h0 = start[i]
                    swing = "left" if s0 < 0 else "right"  # -1: right support, the left foot swings
                    h = h0 + 0.5 * math.remainder(yaw - h0, 2 * math.pi)
                    durations[swing].append((k + 1) * dt - t0)
                    lengths[swing].append((x - x0) * math.cos(h) + (y - y0) * math.sin(h))
                start[i] = ((k + 1) * dt, sign, x, y, yaw)
    out = {"falls": falls, "seconds_per_env": seconds}
    for name, d in (("step_duration_s", durations), ("step_length_m", lengths)):
        r = float(np.mean(d["right"])) if d["right"] else float("nan")
        l = float(np.mean(d["left"])) if d["left"] else float("nan")
        out[name] = {"right": r, "left": l, "n_right": len(d["right"]), "n_left": len(d["left"]),
                     "left_minus_right": l - r, "asymmetry": abs(l - r) / (0.5 * (l + r)) if (l + r) else float("nan")}
    return out


@dataclasses.dataclass
class SymmetrySettings:
    """`cpgwalk symmetry`'s flags (its policies are positional)."""
    seconds: float = seconds(30.0, of="per env, for the action asymmetry (walks on (b))")
    gait_seconds: float = setting(120.0, help="simulated time (s) per env, for the gait L-R asymmetry (walks on (a))")
    seed: int = seed(123, of="the walks (the same for every policy and the baseline)")
    out: Path | None = setting(None, help="JSON file of the table (seed, seconds and a row per policy)")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("policies", nargs="+", type=Path, help="policy files (.pt)")
    add_settings_flags(ap, SymmetrySettings)


def run(args: argparse.Namespace) -> int:
    apply_defaults(args, SymmetrySettings)
    import torch

    from ..rl.mirror import env_mirrors
    from ..rl.policy_file import LoadedPolicy
    for p in args.policies:
        if not p.is_file():
            raise FileNotFoundError(f"{p}: no such policy file")
    if args.out is not None and not args.out.parent.is_dir():
        raise FileNotFoundError(f"--out {args.out}: no such folder {args.out.parent}")
    torch.set_num_threads(1)
    mirrors = env_mirrors()
    zero = lambda o: np.zeros((o.shape[0], ACTION_SIZE), np.float32)  # noqa: E731  (the baseline)
    baseline_states = collect_states(zero, args.seconds, args.seed)
    rows = []
    rows.append({"policy": "baseline", "gait_flat": gait_asymmetry(zero, args.gait_seconds, args.seed)})
    print(json.dumps(rows[-1]))
    for p in args.policies:
        policy = LoadedPolicy(p)
        own = collect_states(policy, args.seconds, args.seed)
        row = {"policy": str(p), "algorithm": policy.config.algorithm, "seed": policy.config.seed,
               "action_asymmetry_own_states": action_asymmetry(policy, own, mirrors),
               "action_asymmetry_baseline_states": action_asymmetry(policy, baseline_states, mirrors),
               "gait_flat": gait_asymmetry(policy, args.gait_seconds, args.seed)}
        rows.append(row)
        print(json.dumps(row))
    if args.out:
        args.out.write_text(json.dumps({"seed": args.seed, "seconds": args.seconds,
                                        "gait_seconds": args.gait_seconds, "rows": rows}, indent=1) + "\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk symmetry", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(ap)
    return run(ap.parse_args(argv))
