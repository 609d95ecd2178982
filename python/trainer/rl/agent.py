"""The PPO learner: policy and value networks, observation normalizer, optimizer, and
one update (clipped surrogate, GAE advantages normalized per batch, value loss, optional
entropy, gradient clipping, learning-rate schedule, and MSL or PSL)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import torch

from .config import TrainConfig
from .mirror import Mirror
from .networks import GaussianPolicy, ValueNet
from .normalizer import ObservationNormalizer
from .symmetry_losses import (gaussian_log_prob, mirror_symmetry_loss, proximal_symmetry_loss, psl_z_fractions,
                              psl_targets)


@dataclass
class Batch:
    """One rollout, flattened over time and envs (raw, unnormalized observations)."""
    obs: torch.Tensor
    actions: torch.Tensor
    log_probs: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor


class PpoAgent:
    def __init__(self, config: TrainConfig, obs_size: int, act_size: int, mirrors: Sequence[Mirror]):
        self.config = config
        self.policy = GaussianPolicy(obs_size, act_size, config.hidden, config.activation, config.init_log_std)
        self.value = ValueNet(obs_size, config.hidden, config.activation)
        self.normalizer = ObservationNormalizer(obs_size, clip=config.obs_clip)
        self.optimizer = torch.optim.Adam(list(self.policy.parameters()) + list(self.value.parameters()),
                                          lr=config.learning_rate, eps=1e-5)
        self.mirrors = list(mirrors)
        self.learning_rate = config.learning_rate
        self.sync_normalizer()

    # The normalizer changes only between updates; what the networks see is frozen during one.
    def sync_normalizer(self) -> None:
        self._frozen_normalizer = self.normalizer.frozen()

    def normalize(self, raw: torch.Tensor) -> torch.Tensor:
        return self._frozen_normalizer(raw)

    def policy_on_raw(self, raw: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The symmetry maps act on raw observations; normalization comes after them."""
        return self.policy(self.normalize(raw))

    @torch.no_grad()
    def act(self, raw_obs: np.ndarray, generator: torch.Generator | None = None,
            deterministic: bool = False, noise: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Actions and their log-probabilities for a batch of raw observations. Values are
        computed for the whole rollout at once afterwards (one batched pass, not one per step).
        `noise`: the standard normal draws to use instead of drawing them from `generator`
        (a Ray worker gets its share of the learner's draws, so that its actions are the
        local trainer's)."""
        obs = torch.as_tensor(raw_obs, dtype=torch.float32)
        mean, log_std = self.policy_on_raw(obs)
        if deterministic:
            action = mean
        else:
            eps = torch.randn(mean.shape, generator=generator) if noise is None else torch.as_tensor(noise)
            action = mean + eps * log_std.exp()
        logp = gaussian_log_prob(action, mean, log_std)
        return action.numpy(), logp.numpy()

    @torch.no_grad()
    def values(self, raw_obs: np.ndarray) -> np.ndarray:
        return self.value(self.normalize(torch.as_tensor(raw_obs, dtype=torch.float32))).numpy()

    def set_learning_rate(self, lr: float) -> None:
        self.learning_rate = float(lr)
        for g in self.optimizer.param_groups:
            g["lr"] = self.learning_rate

    def update(self, batch: Batch, generator: torch.Generator, progress: float) -> dict[str, float]:
        """Epochs of minibatch SGD on one batch. `progress` in [0, 1] drives the linear schedule."""
        cfg = self.config
        if cfg.lr_schedule == "linear":
            self.set_learning_rate(cfg.learning_rate * max(1.0 - progress, 0.0))
        adv = batch.advantages
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
        norm_obs = self.normalize(batch.obs)
        use_psl = cfg.algorithm == "ppo+psl" and self.mirrors
        use_msl = cfg.algorithm == "ppo+msl" and self.mirrors
        targets = psl_targets(self.policy_on_raw, batch.obs, batch.actions, batch.log_probs,
                              self.mirrors) if use_psl else None
        n = batch.obs.shape[0]
        mb = n // cfg.minibatches
        stats = {"policy_loss": 0.0, "value_loss": 0.0, "symmetry_loss": 0.0, "entropy": 0.0,
                 "approx_kl": 0.0, "clip_fraction": 0.0}
        if use_psl:
            stats["psl_active"] = 0.0
        count = 0
        for _ in range(cfg.epochs):
            perm = torch.randperm(n, generator=generator)
            for k in range(cfg.minibatches):
                idx = perm[k * mb:(k + 1) * mb]
                mean, log_std = self.policy(norm_obs[idx])
                logp = gaussian_log_prob(batch.actions[idx], mean, log_std)
                log_ratio = logp - batch.log_probs[idx]
                ratio = log_ratio.exp()
                a = adv[idx]
                pg_loss = -torch.min(ratio * a, torch.clamp(ratio, 1 - cfg.clip_eps, 1 + cfg.clip_eps) * a).mean()
                v_loss = ((self.value(norm_obs[idx]) - batch.returns[idx]) ** 2).mean()
                entropy = (log_std + 0.5 * math.log(2 * math.pi * math.e)).sum(-1).mean()
                sym = torch.zeros(())
                if use_psl:
                    psl_out: dict = {}
                    sym = proximal_symmetry_loss(self.policy_on_raw, targets, cfg.clip_eps,
                                                 cfg.symmetry_weight, index=idx, out=psl_out)
                    stats["psl_active"] += psl_out["psl_active"]
                elif use_msl:
                    sym = mirror_symmetry_loss(self.policy_on_raw, batch.obs[idx], self.mirrors,
                                               cfg.symmetry_weight)
                loss = pg_loss + cfg.value_coef * v_loss - cfg.entropy_coef * entropy + sym
                self.optimizer.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(list(self.policy.parameters()) + list(self.value.parameters()),
                                               cfg.max_grad_norm)
                self.optimizer.step()
                with torch.no_grad():
                    kl = ((ratio - 1) - log_ratio).mean().item()
                    stats["policy_loss"] += pg_loss.item()
                    stats["value_loss"] += v_loss.item()
                    stats["symmetry_loss"] += float(sym.item())
                    stats["entropy"] += entropy.item()
                    stats["approx_kl"] += kl
                    stats["clip_fraction"] += ((ratio - 1).abs() > cfg.clip_eps).float().mean().item()
                    count += 1
                if cfg.lr_schedule == "kl":
                    # KL-adaptive (as in rsl_rl): shrink the step when the policy moves too far.
                    if kl > 2.0 * cfg.target_kl:
                        self.set_learning_rate(max(self.learning_rate / 1.5, 1e-5))
                    elif kl < cfg.target_kl / 2.0:
                        self.set_learning_rate(min(self.learning_rate * 1.5, 1e-2))
        out = {k: v / max(count, 1) for k, v in stats.items()}
        if use_psl:
            out.update(psl_z_fractions(targets, cfg.clip_eps))
        out["learning_rate"] = self.learning_rate
        out["std"] = float(self.policy.log_std.exp().mean().item())
        return out

    def state_dict(self) -> dict:
        return {"policy": self.policy.state_dict(), "value": self.value.state_dict(),
                "optimizer": self.optimizer.state_dict(), "normalizer": self.normalizer.state_dict(),
                "learning_rate": self.learning_rate}

    def load_state_dict(self, d: dict) -> None:
        self.policy.load_state_dict(d["policy"])
        self.value.load_state_dict(d["value"])
        self.optimizer.load_state_dict(d["optimizer"])
        self.normalizer.load_state_dict(d["normalizer"])
        self.set_learning_rate(d["learning_rate"])
        self.sync_normalizer()


def gae(rewards: np.ndarray, values: np.ndarray, next_values: np.ndarray, dones: np.ndarray,
        gamma: float, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """Generalized advantage estimation over [T, N] arrays. `next_values[t]` is the value
    of the state after step t (0 where the episode terminated; the value of the final
    observation where it was truncated); `dones[t]` cuts the recursion at episode ends."""
    T = rewards.shape[0]
    adv = np.zeros_like(rewards)
    last = np.zeros(rewards.shape[1], dtype=rewards.dtype)
    for t in reversed(range(T)):
        delta = rewards[t] + gamma * next_values[t] - values[t]
        last = delta + gamma * lam * (1.0 - dones[t]) * last
        adv[t] = last
    return adv, adv + values
