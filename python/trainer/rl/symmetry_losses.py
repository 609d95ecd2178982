"""The two symmetry losses compared in the paper, as pure functions of tensors.

MSL (Yu et al.): w * mean_i || mu(s_i) - g(mu(f(s_i))) ||^2. The paper writes a sum over
the batch; we take the mean so that the weight does not depend on the batch size.

PSL (this paper): L = -w * E_t[min(x_t, 1 + eps)] with
    x_t = min(pi_theta(a'_t | f(s_t)), pi_old(a_t | s_t)) / pi_old(a'_t | f(s_t)),
    a'_t = g(mean of pi_old at s_t),
computed in log space. The pi_old terms and a' are constants of the update: compute them
once, before the epochs, with `psl_targets`. With N symmetries the generalized PSL is the
mean over t and over the symmetries.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import torch

from .mirror import Mirror

# (mean, log_std) of the Gaussian policy for a batch of observations.
PolicyFn = Callable[[torch.Tensor], tuple[torch.Tensor, torch.Tensor]]


def gaussian_log_prob(action: torch.Tensor, mean: torch.Tensor, log_std: torch.Tensor) -> torch.Tensor:
    """Log density of a diagonal Gaussian, summed over the action dimensions."""
    var_term = ((action - mean) / log_std.exp()) ** 2
    return -0.5 * (var_term + 2 * log_std + math.log(2 * math.pi)).sum(-1)


def mirror_symmetry_loss(policy: PolicyFn, obs: torch.Tensor, mirrors: Sequence[Mirror],
                         weight: float) -> torch.Tensor:
    """w * mean over samples (and symmetries) of || mu(s) - g(mu(f(s))) ||^2."""
    mean, _ = policy(obs)
    total = obs.new_zeros(())
    for m in mirrors:
        mirrored_mean, _ = policy(m.f(obs))
        total = total + ((mean - m.g(mirrored_mean)) ** 2).sum(-1).mean()
    return weight * total / len(mirrors)


@dataclass
class PslTargets:
    """The constants of one update, per symmetry: f(s), a' = g(mu_old(s)),
    log pi_old(a' | f(s)), and the shared log pi_old(a | s)."""

    mirrored_obs: list[torch.Tensor]
    symmetric_actions: list[torch.Tensor]
    old_log_prob_symmetric: list[torch.Tensor]
    old_log_prob: torch.Tensor


@torch.no_grad()
def psl_targets(old_policy: PolicyFn, obs: torch.Tensor, actions: torch.Tensor,
                old_log_prob: torch.Tensor, mirrors: Sequence[Mirror]) -> PslTargets:
    """Computed once per update with the policy as it was when the batch was collected."""
    old_mean, _ = old_policy(obs)
    mirrored, sym_actions, sym_logp = [], [], []
    for m in mirrors:
        fs = m.f(obs)
        a_sym = m.g(old_mean)  # from the old MEAN, not from the sampled action
        mean_fs, log_std_fs = old_policy(fs)
        mirrored.append(fs)
        sym_actions.append(a_sym)
        sym_logp.append(gaussian_log_prob(a_sym, mean_fs, log_std_fs))
    del actions  # documented input: the sampled actions only enter through old_log_prob
    return PslTargets(mirrored, sym_actions, sym_logp, old_log_prob.detach())


@torch.no_grad()
def psl_z_fractions(targets: PslTargets, clip_eps: float) -> dict[str, float]:
    """Where the samples of an update fall, with z = pi_old(a|s) / pi_old(a'|f(s)) (over
    samples and symmetries): z < 1 (min(x', z) is z at the start, so the loss only acts once
    the policy moves a' below the sampled action's likelihood), 1 <= z < 1 + eps, and
    z >= 1 + eps (the paper's common case: the cap 1 + eps bounds the pull)."""
    log_z = torch.cat([targets.old_log_prob - s for s in targets.old_log_prob_symmetric])
    cap = math.log1p(clip_eps)
    below = (log_z < 0).float().mean().item()
    above = (log_z >= cap).float().mean().item()
    return {"psl_z_below_1": below, "psl_z_1_to_cap": 1.0 - below - above, "psl_z_above_cap": above}


def proximal_symmetry_loss(policy: PolicyFn, targets: PslTargets, clip_eps: float,
                           weight: float, index: torch.Tensor | None = None,
                           out: dict | None = None) -> torch.Tensor:
    """-w * mean_t mean_i min(x_t,i, 1 + eps), on the minibatch `index` of the targets.
    With `out`, out["psl_active"] is the share of terms with a gradient (x' < z and
    x' < 1 + eps: the min and the cap both pass x' through)."""
    cap = math.log1p(clip_eps)
    total = None
    active = []
    for fs, a_sym, logp_old_sym in zip(targets.mirrored_obs, targets.symmetric_actions,
                                       targets.old_log_prob_symmetric):
        logp_old = targets.old_log_prob
        if index is not None:
            fs, a_sym, logp_old_sym, logp_old = fs[index], a_sym[index], logp_old_sym[index], logp_old[index]
        mean, log_std = policy(fs)
        logp_new_sym = gaussian_log_prob(a_sym, mean, log_std)
        log_x = torch.minimum(logp_new_sym, logp_old) - logp_old_sym
        term = torch.exp(torch.clamp(log_x, max=cap)).mean()  # min(x, 1 + eps), in log space
        total = term if total is None else total + term
        if out is not None:
            active.append(((logp_new_sym < logp_old) & (log_x < cap)).float().mean().item())
    if out is not None:
        out["psl_active"] = sum(active) / len(active)
    return -weight * total / len(targets.mirrored_obs)
