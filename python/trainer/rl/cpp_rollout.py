"""Rollouts in C++ (`TrainConfig.rollout = "cpp"`): the batched env runs the learner's
policy itself for the whole rollout (cpp/sim/env/include/cpgwalk/sim/env/policy_rollout.h),
with no Python and no barrier between steps.

What stays with torch: the exploration noise, drawn from the learner's generator exactly
as `PpoAgent.act` draws it on the Python path (one [N, A] standard normal per step, so the
generator is consumed alike and a Ray worker gets its share), and, after the rollout, the
log-probabilities of the actions taken (one batched pass over the rollout, like the values).
What the C++ side computes: the frozen normalizer in float32 and the MLP's mean (to float
tolerance of torch's, tests/python/test_cpp_rollout.py), action = mean + noise * std.

The two paths are each deterministic (exact resume, Ray workers equal the local run) but
not equal to each other bit for bit: an action that differs from torch's in the last bit
leads the contact dynamics elsewhere within some seconds, as another seed would.
"""
from __future__ import annotations

import numpy as np
import torch
from torch import nn

from ..envs import RolloutPolicy
from .agent import PpoAgent
from .symmetry_losses import gaussian_log_prob

def draw_noise(generator: torch.Generator, steps: int, num_envs: int, act_size: int) -> np.ndarray:
    """[steps, N, A] standard normals, drawn as `PpoAgent.act` draws them step by step."""
    return np.stack([torch.randn((num_envs, act_size), generator=generator).numpy() for _ in range(steps)])


def policy_arrays(agent: PpoAgent) -> dict:
    """The policy as the rollout acts with it, as plain arrays: the mean network's layers,
    the normalizer's frozen float32 statistics (those the learner applies between updates)
    and exp(log_std)."""
    frozen = agent.normalizer.frozen()  # what sync_normalizer froze: the same statistics
    linears = [m for m in agent.policy.mean_net if isinstance(m, nn.Linear)]
    with torch.no_grad():
        return {"layers": [(m.weight.detach().numpy().copy(), m.bias.detach().numpy().copy()) for m in linears],
                "activation": agent.config.activation, "obs_mean": frozen.mean.numpy().copy(),
                "obs_std": frozen.std.numpy().copy(), "obs_clip": float(frozen.clip),
                "action_std": agent.policy.log_std.detach().exp().numpy().copy()}


def rollout_policy(arrays: dict) -> RolloutPolicy:
    return RolloutPolicy(arrays["layers"], arrays["activation"], arrays["obs_mean"], arrays["obs_std"],
                         arrays["obs_clip"], arrays["action_std"])


def run_cpp_rollout(env, agent: PpoAgent, obs: np.ndarray, noise: np.ndarray):
    """A rollout of env from `obs` with the C++ policy: a `trainer.Rollout` whose log_probs
    are still zeros (`fill_log_probs`, on the learner)."""
    from .trainer import Rollout  # the trainer imports this module only on this path
    r = env.rollout(rollout_policy(policy_arrays(agent)), np.ascontiguousarray(obs, np.float32),
                    np.ascontiguousarray(noise, np.float32))
    T, N = r["rewards"].shape
    return Rollout(obs=r["observations"], actions=r["actions"], log_probs=np.zeros((T, N), np.float32),
                   rewards=r["rewards"], next_obs=r["next_observations"],
                   terminated=r["terminated"].astype(np.float32),
                   done=(r["terminated"] | r["truncated"]).astype(np.float32), last_obs=r["last_observations"])


@torch.no_grad()
def fill_log_probs(agent: PpoAgent, rollout) -> None:
    """log pi(a | s) of the rollout's actions under the policy that took them, in one batched pass."""
    T, N, O = rollout.obs.shape
    mean, log_std = agent.policy_on_raw(torch.as_tensor(rollout.obs.reshape(T * N, O)))
    actions = torch.as_tensor(rollout.actions.reshape(T * N, -1))
    rollout.log_probs = gaussian_log_prob(actions, mean, log_std).numpy().reshape(T, N)


def collect_cpp(env, agent: PpoAgent, generator: torch.Generator, obs: np.ndarray, steps: int):
    """The local trainer's rollout on the C++ path: noise, rollout, log-probs."""
    noise = draw_noise(generator, steps, obs.shape[0], env.action_size)
    rollout = run_cpp_rollout(env, agent, obs, noise)
    fill_log_probs(agent, rollout)
    return rollout
