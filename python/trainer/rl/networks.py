"""Separate policy and value networks; a Gaussian policy with a learned,
state-independent log standard deviation."""
from __future__ import annotations

from typing import Sequence

import torch
from torch import nn


def mlp(inputs: int, hidden: Sequence[int], outputs: int, activation: str, out_gain: float) -> nn.Sequential:
    acts = {"tanh": nn.Tanh, "elu": nn.ELU, "relu": nn.ReLU}
    if activation not in acts:
        raise ValueError(f"activation must be one of {sorted(acts)}, got '{activation}'")
    layers: list[nn.Module] = []
    size = inputs
    for h in hidden:
        lin = nn.Linear(size, h)
        nn.init.orthogonal_(lin.weight, gain=2 ** 0.5)
        nn.init.zeros_(lin.bias)
        layers += [lin, acts[activation]()]
        size = h
    out = nn.Linear(size, outputs)
    nn.init.orthogonal_(out.weight, gain=out_gain)
    nn.init.zeros_(out.bias)
    layers.append(out)
    return nn.Sequential(*layers)


class GaussianPolicy(nn.Module):
    def __init__(self, obs_size: int, act_size: int, hidden: Sequence[int], activation: str,
                 init_log_std: float):
        super().__init__()
        self.mean_net = mlp(obs_size, hidden, act_size, activation, out_gain=0.01)
        self.log_std = nn.Parameter(torch.full((act_size,), float(init_log_std)))

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mean = self.mean_net(obs)
        return mean, self.log_std.expand_as(mean)


class ValueNet(nn.Module):
    def __init__(self, obs_size: int, hidden: Sequence[int], activation: str):
        super().__init__()
        self.net = mlp(obs_size, hidden, 1, activation, out_gain=1.0)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.net(obs).squeeze(-1)
