"""Issue 12's long-run figure: the training curve beside the validation curve.

    python tools/validation_curve.py --run docs/results/long_run/b_psl \
        --validation docs/results/long_run/validation.jsonl \
        [--point 3006464=docs/results/recipe/gamma0995/policy.pt] --out docs/results/long_run/curve.png

Left: the run's training reward per episode and training episode length against steps
(progress.csv). Right: each validated policy's mean episode duration on (b) and (a) at
0 N (mean +- 95 % interval over its episodes, from `cpgwalk evaluate --results`), one series
per physics preset the rows were evaluated under, at the policy's step count: taken from a snapshot's name (`policy_<steps>.pt`) or given with
--point STEPS=PATH. The baseline's rows, if present, are drawn as horizontal lines.
"""
from __future__ import annotations

import argparse
import csv
import json
import re
from pathlib import Path

import numpy as np


def read_rows(path: Path) -> list[dict]:
    rows = []
    for line in path.read_text().splitlines():
        if line.strip():
            d = json.loads(line)
            if d.get("type") == "config":
                rows.append(d["row"])
    return rows


def policy_steps(policy: str, points: dict[str, int]) -> int | None:
    if policy in points:
        return points[policy]
    m = re.search(r"policy_(\d+)\.pt$", policy)
    return int(m.group(1)) if m else None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", type=Path, required=True)
    ap.add_argument("--validation", type=Path, action="append", required=True)
    ap.add_argument("--point", action="append", default=[], metavar="STEPS=PATH")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args()
    points = {}
    for spec in args.point:
        steps, sep, path = spec.partition("=")
        if not sep or not steps.isdigit():
            raise SystemExit(f"--point {spec!r}: expected STEPS=PATH")
        points[path] = int(steps)
    with open(args.run / "progress.csv", newline="") as fh:
        prog = list(csv.DictReader(fh))
    steps = np.array([float(r["steps"]) for r in prog]) / 1e6
    reward = np.array([float(r["reward_per_episode"]) for r in prog])
    length = np.array([float(r["episode_s"]) for r in prog])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(12, 4.5))
    ax0.plot(steps, reward, color="tab:blue", lw=1.2, label="reward per episode")
    ax0.set_xlabel("time steps (millions)")
    ax0.set_ylabel("training reward per episode (last 100 episodes)")
    ax0b = ax0.twinx()
    ax0b.plot(steps, length, color="tab:grey", lw=0.8, alpha=0.7, label="episode length")
    ax0b.set_ylabel("training episode length (s)")
    ax0.set_title(f"training: {args.run.name}")
    ax0.grid(alpha=0.3)

    rows = [r for path in args.validation for r in read_rows(path)]
    colours = {"b": "tab:blue", "a": "tab:green"}
    # One series per scenario and physics preset (a run that switched presets is validated
    # under both at the switch): the preset a row was evaluated under is in the row.
    presets = sorted({r.get("physics_preset", "default") for r in rows}, key=lambda x: (x != "default", x))
    markers, dashes = ["o", "s", "^", "D"], ["--", ":", "-.", (0, (5, 1))]
    table = []
    for scen in ("b", "a"):
        for k, preset in enumerate(presets):
            mine = [r for r in rows if r["scenario"] == scen and r["force_n"] == 0
                    and r.get("physics_preset", "default") == preset]
            pts = sorted(((policy_steps(r["policy"], points), r) for r in mine
                          if policy_steps(r["policy"], points) is not None), key=lambda pr: pr[0])
            tag = f"({scen}), {preset}" if len(presets) > 1 else f"({scen})"
            if pts:
                x = np.array([p for p, _ in pts]) / 1e6
                y = np.array([r["mean_duration_s"] for _, r in pts])
                e = np.array([r["ci95_duration_s"] for _, r in pts])
                ax1.errorbar(x, y, yerr=e, marker=markers[k % 4], capsize=3, color=colours[scen],
                             alpha=1.0 if k == 0 else 0.7, label=f"policy on {tag}")
                table += [(scen, preset, p, r) for p, r in pts]
            base = [r for r in mine if r["policy"] == "baseline"]
            if base:
                ax1.axhline(base[0]["mean_duration_s"], ls=dashes[k % 4], color=colours[scen], lw=1,
                            label=f"baseline on {tag}")
    right = max([steps.max()] + [p / 1e6 for _, _, p, _ in table])
    ax0.set_xlim(0, right * 1.03)
    ax1.set_xlim(0, right * 1.03)
    cap = max((r["cap_s"] for r in rows), default=None)
    ax1.set_yscale("log")
    ax1.set_xlabel("time steps (millions)")
    ax1.set_ylabel("validation episode duration (s), 0 N" + (f", cap {cap:g} s" if cap else ""))
    ax1.set_title("validation (seed %s, %s episodes)" % (rows[0]["seed"], rows[0]["episodes"]) if rows else "validation")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    for scen, preset, p, r in table:
        print(f"({scen}) {preset:>10s} {p:>10d} steps: {r['mean_duration_s']:.1f} +- {r['ci95_duration_s']:.1f} s, "
              f"r/t {r['reward_per_s']:.2f}, capped {r['capped']}/{r['episodes']}")


if __name__ == "__main__":
    main()
