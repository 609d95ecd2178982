"""One-off script (the PSL study's weight pilot, not part of the package): how hard each
symmetry loss pulls, per unit weight, at a given point of training.

MSL's weight sets where its pull balances PPO's (its gradient grows with the asymmetry);
PSL's weight scales a pull that does not depend on how asymmetric the policy is. To
compare the two at equal strength, this measures, on one rollout batch collected by a
run's checkpoint, the policy-gradient norms of the PPO surrogate, of PSL at w = 1 and of
MSL at w = 1 (all at theta = theta_old, the start of an update, on the full batch), and
the MSL weight whose pull equals PSL's at a given PSL weight.

    python tools/symmetry_weight_pilot.py RUN_DIR [RUN_DIR ...] --psl-weight 0.01 --out F.json

The run folders are read, never written (each is copied to a temporary folder first).
"""
from __future__ import annotations

import argparse
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np
import torch

from cpgwalk.rl.symmetry_losses import (gaussian_log_prob, mirror_symmetry_loss, proximal_symmetry_loss,
                                        psl_targets, psl_z_fractions)
from cpgwalk.rl.trainer import Trainer, env_seed
from cpgwalk.rl.config import TrainConfig


def grad_norm(loss: torch.Tensor, params: list[torch.Tensor]) -> float:
    grads = torch.autograd.grad(loss, params, allow_unused=True)
    return float(torch.sqrt(sum((g ** 2).sum() for g in grads if g is not None)))


def measure(run_dir: Path) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / run_dir.name
        shutil.copytree(run_dir, copy, ignore=shutil.ignore_patterns("tensorboard", "snapshots"))
        cfg = TrainConfig.load(copy / "config.json")
        trainer = Trainer(cfg, copy, resume=True, quiet=True)
        agent = trainer.agent
        obs = trainer.env.reset(env_seed(cfg.seed, trainer.updates_done))
        ep = np.zeros(cfg.num_envs)
        batch, _, _ = trainer._collect(obs, ep.copy(), ep.copy())
    params = list(agent.policy.parameters())
    adv = (batch.advantages - batch.advantages.mean()) / (batch.advantages.std() + 1e-8)
    mean, log_std = agent.policy(agent.normalize(batch.obs))
    ratio = (gaussian_log_prob(batch.actions, mean, log_std) - batch.log_probs).exp()
    eps = cfg.clip_eps
    pg = -torch.min(ratio * adv, torch.clamp(ratio, 1 - eps, 1 + eps) * adv).mean()
    targets = psl_targets(agent.policy_on_raw, batch.obs, batch.actions, batch.log_probs, agent.mirrors)
    out: dict = {}
    psl = proximal_symmetry_loss(agent.policy_on_raw, targets, eps, 1.0, out=out)
    msl = mirror_symmetry_loss(agent.policy_on_raw, batch.obs, agent.mirrors, 1.0)
    g_pg, g_psl, g_msl = grad_norm(pg, params), grad_norm(psl, params), grad_norm(msl, params)
    return {"run": str(run_dir), "steps": trainer.steps_done, "algorithm": cfg.algorithm,
            "samples": int(batch.obs.shape[0]), "grad_ppo_surrogate": g_pg, "grad_psl_w1": g_psl,
            "grad_msl_w1": g_msl, "msl_value_w1": msl.item(), "psl_active_at_start": out["psl_active"],
            **psl_z_fractions(targets, eps)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--psl-weight", type=float, default=0.01)
    p.add_argument("--out", type=Path)
    args = p.parse_args()
    torch.set_num_threads(1)
    rows = []
    for run in args.runs:
        r = measure(run)
        r["msl_weight_equal_pull"] = args.psl_weight * r["grad_psl_w1"] / r["grad_msl_w1"]
        rows.append(r)
        print(json.dumps(r))
    if args.out:
        args.out.write_text(json.dumps({"psl_weight": args.psl_weight, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
