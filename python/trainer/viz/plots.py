"""Figures people would rather look at than read: an episode's COM/ZMP/feet trajectories
and joint tracking (from the CSV of `cpgwalk-gait --csv`), training curves (from the
progress.csv of one or more runs) and the sweep's evolution figure."""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Sequence

import numpy as np


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such CSV file")
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise ValueError(f"{path}: no rows")
    out = {}
    for key in rows[0]:
        try:
            out[key] = np.array([float(r[key]) for r in rows])
        except ValueError:
            out[key] = np.array([r[key] for r in rows])
    return out


def episode_figure(csv_path: Path, out: Path, joints: Sequence[str] = ("RHipSag", "RKneeSag", "RAnkSag", "RHipLat")) -> dict:
    """Top view of COM (reference and measured), ZMP and feet; x/y against time; and the
    tracking of a few joints (target vs measured)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    d = _read_csv(csv_path)
    need = ["time_s", "com_ref_x_m", "com_ref_y_m", "zmp_ref_x_m", "zmp_ref_y_m", "com_x_m", "com_y_m",
            "rfoot_ref_x_m", "rfoot_ref_y_m", "lfoot_ref_x_m", "lfoot_ref_y_m"]
    missing = [k for k in need if k not in d]
    if missing:
        raise ValueError(f"{csv_path}: not a cpgwalk-gait CSV (missing columns {', '.join(missing)})")
    t = d["time_s"]
    fig = plt.figure(figsize=(13, 8))
    ax = fig.add_subplot(2, 2, 1)
    ax.plot(d["rfoot_ref_x_m"], d["rfoot_ref_y_m"], color="tab:red", lw=1, label="right foot")
    ax.plot(d["lfoot_ref_x_m"], d["lfoot_ref_y_m"], color="tab:blue", lw=1, label="left foot")
    ax.plot(d["zmp_ref_x_m"], d["zmp_ref_y_m"], color="tab:green", lw=0.8, label="ZMP (LIPM of the COM oscillators)")
    ax.plot(d["com_ref_x_m"], d["com_ref_y_m"], "k--", lw=1.2, label="COM reference")
    ax.plot(d["com_x_m"], d["com_y_m"], color="tab:orange", lw=1.5, label="COM measured")
    ax.set_xlabel("x (m, world)")
    ax.set_ylabel("y (m, world)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=7)
    ax.set_title("top view")
    for i, axis in enumerate("xy"):
        a = fig.add_subplot(2, 2, 2 + i)
        a.plot(t, d[f"com_ref_{axis}_m"], "k--", lw=1, label="COM reference")
        a.plot(t, d[f"com_{axis}_m"], color="tab:orange", lw=1.3, label="COM measured")
        a.plot(t, d[f"zmp_ref_{axis}_m"], color="tab:green", lw=0.8, label="ZMP")
        a.plot(t, d[f"rfoot_ref_{axis}_m"], color="tab:red", lw=0.8, label="right foot")
        a.plot(t, d[f"lfoot_ref_{axis}_m"], color="tab:blue", lw=0.8, label="left foot")
        a.set_xlabel("time (s)")
        a.set_ylabel(f"{axis} (m, world)")
        a.legend(fontsize=7)
    a = fig.add_subplot(2, 2, 4)
    worst = {}
    for j, name in enumerate(joints):
        tgt, meas = d.get(f"target_{name}_rad"), d.get(f"q_{name}_rad")
        if tgt is None or meas is None:
            raise ValueError(f"{csv_path}: no target/measured columns for joint {name}")
        c = f"C{j}"
        a.plot(t, tgt, "--", color=c, lw=1)
        a.plot(t, meas, "-", color=c, lw=1.2, label=name)
        worst[name] = float(np.max(np.abs(tgt - meas)))
    a.set_xlabel("time (s)")
    a.set_ylabel("joint angle (rad): dashed target, solid measured")
    a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return {"figure": str(out), "seconds": float(t[-1] - t[0]), "max_tracking_error_rad": worst}


def training_figure(run_dirs: Sequence[Path], out: Path) -> dict:
    """Reward per episode, episode length and the losses against environment steps."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(12, 7))
    panels = [("reward_per_episode", "average reward per episode"), ("episode_s", "episode length (s)"),
              ("symmetry_loss", "symmetry loss"), ("std", "policy std")]
    summary = {}
    for run in run_dirs:
        d = _read_csv(Path(run) / "progress.csv")
        steps = d["steps"] / 1e3
        for ax, (key, label) in zip(axes.ravel(), panels):
            ax.plot(steps, d[key], lw=1.2, label=Path(run).name)
            ax.set_xlabel("time steps (x1000)")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        summary[str(run)] = {"steps": int(d["steps"][-1]), "last_reward_per_episode": float(d["reward_per_episode"][-1]),
                             "last_episode_s": float(d["episode_s"][-1])}
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return {"figure": str(out), "runs": summary}


def read_curve(run_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    steps, reward = [], []
    with open(Path(run_dir) / "progress.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["reward_per_episode"] not in ("", "nan"):
                steps.append(int(row["steps"]))
                reward.append(float(row["reward_per_episode"]))
    return np.asarray(steps), np.asarray(reward)


def evolution_figure(specs: Sequence[dict], png: Path) -> None:
    """The sweep's figure (the paper's evolution figure): per batch size, each run's reward
    per episode against time steps dotted and the mean per algorithm solid."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    batches = sorted({s["config"]["steps_per_env"] for s in specs}, reverse=True)
    algos = list(dict.fromkeys(s["config"]["algorithm"] for s in specs))
    colors = dict(zip(algos, ["tab:gray", "tab:blue", "tab:red", "tab:green"]))
    fig, axes = plt.subplots(1, len(batches), figsize=(5 * len(batches), 3.8), squeeze=False)
    for ax, batch in zip(axes[0], batches):
        for algo in algos:
            curves = []
            for s in specs:
                if s["config"]["steps_per_env"] == batch and s["config"]["algorithm"] == algo:
                    x, y = read_curve(Path(s["run_dir"]))
                    if len(x):
                        ax.plot(x / 1e3, y, ":", color=colors[algo], lw=1)
                        curves.append((x, y))
            if curves:
                grid = curves[0][0]
                ys = [np.interp(grid, x, y) for x, y in curves]
                ax.plot(grid / 1e3, np.mean(ys, axis=0), "-", color=colors[algo], lw=2, label=algo.upper())
        n_envs = specs[0]["config"]["num_envs"]
        ax.set_title(f"{batch} samples/env x {n_envs} envs")
        ax.set_xlabel("time steps (x1000)")
        ax.set_ylabel("average reward per episode")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
