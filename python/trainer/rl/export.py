"""Export a policy file to the plain-text MLP format the C++ side reads
(cpp/sim/env/include/cpgwalk/sim/env/mlp_policy.h documents it)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from torch import nn

from ..files import write_atomic
from .policy_file import LoadedPolicy, trained_step_adjustment


def _numbers(values) -> str:
    return " ".join(repr(float(v)) for v in np.asarray(values, dtype=np.float64).ravel())


def _step_adjustment_field(p: LoadedPolicy) -> str:
    """The header's format 3 field: the engine's step adjustment the policy was trained with,
    only when it was on, so that the export of every other policy stays the format 2 file
    it always was."""
    gain, max_m, deadband_m = trained_step_adjustment(p)
    return f" step_adjustment {gain!r} {max_m!r} {deadband_m!r}" if gain > 0 else ""


def export_mlp_text(policy_path: Path, out_path: Path) -> Path:
    p = LoadedPolicy(Path(policy_path))
    linears = [m for m in p.policy.mean_net if isinstance(m, nn.Linear)]
    adjustment = _step_adjustment_field(p)
    lines = [f"cpgwalk-mlp {3 if adjustment else 2}",
             f"obs_size {p.obs_size} act_size {p.act_size} activation {p.config.activation} "
             f"layers {len(linears)} clip {p.normalizer.clip!r} epsilon {p.normalizer.epsilon!r} "
             f"physics {p.config.physics_preset}{adjustment}",
             "mean " + _numbers(p.normalizer.mean), "var " + _numbers(p.normalizer.var)]
    for lin in linears:
        w = lin.weight.detach().numpy()
        lines += [f"layer {w.shape[1]} {w.shape[0]}", _numbers(w), _numbers(lin.bias.detach().numpy())]
    return write_atomic(out_path, "\n".join(lines) + "\n")
