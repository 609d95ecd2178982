"""Signed permutations (the symmetry maps f and g) applied to torch batches."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import torch


@dataclass(frozen=True)
class Mirror:
    """out[..., i] = sign[i] * x[..., source[i]], for observations (f) and actions (g)."""

    name: str
    obs_source: torch.Tensor  # long [O]
    obs_sign: torch.Tensor    # float [O]
    act_source: torch.Tensor  # long [A]
    act_sign: torch.Tensor    # float [A]

    @staticmethod
    def from_lists(name: str, obs_source: Sequence[int], obs_sign: Sequence[float],
                   act_source: Sequence[int], act_sign: Sequence[float]) -> "Mirror":
        for label, src, sign in (("observation", obs_source, obs_sign), ("action", act_source, act_sign)):
            if len(src) != len(sign):
                raise ValueError(f"mirror '{name}': {label} source has {len(src)} entries, sign {len(sign)}")
            if sorted(src) != list(range(len(src))):
                raise ValueError(f"mirror '{name}': {label} source is not a permutation of 0..{len(src) - 1}")
            if any(s not in (-1.0, 1.0) for s in sign):
                raise ValueError(f"mirror '{name}': {label} signs must be +1 or -1")
        return Mirror(name, torch.as_tensor(np.asarray(obs_source), dtype=torch.long),
                      torch.as_tensor(np.asarray(obs_sign), dtype=torch.float32),
                      torch.as_tensor(np.asarray(act_source), dtype=torch.long),
                      torch.as_tensor(np.asarray(act_sign), dtype=torch.float32))

    def f(self, obs: torch.Tensor) -> torch.Tensor:
        return obs[..., self.obs_source] * self.obs_sign

    def g(self, act: torch.Tensor) -> torch.Tensor:
        return act[..., self.act_source] * self.act_sign


def env_mirrors() -> list[Mirror]:
    """The learning environment's symmetries (`envs.SYMMETRIES`, from the C++ layouts)."""
    from ..envs import SYMMETRIES
    return [Mirror.from_lists(s["name"], s["obs_source"], s["obs_sign"], s["act_source"], s["act_sign"])
            for s in SYMMETRIES]
