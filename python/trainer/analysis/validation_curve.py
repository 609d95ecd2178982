"""`cpgwalk curve`: the long run's figure, the training curve beside the validation curve.

    cpgwalk curve --run docs/results/long_run/b_psl [--run BRANCH ...] \
        --validation docs/results/long_run/validation.jsonl \
        [--point 3006464=docs/results/recipe/gamma0995/policy.pt] --out docs/results/long_run/curve.png

Left: each run's training reward per episode against steps (progress.csv; with one run,
also its training episode length). Right: each validated policy's mean episode duration on (b) and (a) at
0 N (mean +- 95 % interval over its episodes, from `cpgwalk evaluate --results`), one series
per run, scenario and physics preset the rows were evaluated under, at the policy's step
count: taken from a snapshot's name (`RUN/snapshots/policy_<steps>.pt`, which also names
its run) or given with --point STEPS=PATH (the first run's). The baseline's rows, if
present, are drawn as horizontal lines.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import re
from pathlib import Path

import numpy as np

from ..settings import setting
from ..settings_flags import add_settings_flags, apply_defaults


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


def policy_run(policy: str, runs: list[str], points: dict[str, int]) -> str | None:
    """The run a validated policy belongs to: the run whose folder name is a component of
    the policy's path (RUN/snapshots/policy_N.pt); a --point policy belongs to the first
    run; the baseline to none."""
    if policy == "baseline":
        return None
    parts = Path(policy).parts
    for name in runs:
        if name in parts:
            return name
    return runs[0] if policy in points else None


def read_progress(run: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    with open(run / "progress.csv", newline="") as fh:
        prog = list(csv.DictReader(fh))
    if not prog:
        raise ValueError(f"--run {run}: progress.csv has no rows")
    col = lambda k: np.array([float(r[k]) for r in prog])  # noqa: E731
    return col("steps") / 1e6, col("reward_per_episode"), col("episode_s")


def fork_points(run: Path, runs: list[str]) -> tuple[str, int] | None:
    """(source run, steps) of a branch made with `cpgwalk train --fork-from` from one of
    `runs`, from its config.json; None for a run that is not such a branch."""
    try:
        forks = json.loads((run / "config.json").read_text()).get("forked_from") or []
    except FileNotFoundError:
        return None
    for record in forks[-1:]:  # the last fork made this run; earlier ones came with its source
        parts = Path(record["checkpoint"]).parts
        for name in runs:
            if name != run.name and name in parts:
                return name, int(record["steps"])
    return None


def series(rows: list[dict], runs: list[str], points: dict[str, int],
           forks: dict[str, tuple[str, int]] | None = None) -> list[tuple]:
    """(run, scenario, preset, [(steps, row), ...]) for every validated (run, scenario,
    physics preset) at 0 N, in the order of the runs, (b) before (a). A branch's series
    starts at its source's policy at the fork, when that was validated."""
    forks = forks or {}
    out = []
    presets = sorted({r.get("physics_preset", "default") for r in rows}, key=lambda x: (x != "default", x))

    def mine(name, scen, preset, at=None):
        return [(policy_steps(r["policy"], points), r) for r in rows
                if r["scenario"] == scen and r["force_n"] == 0
                and r.get("physics_preset", "default") == preset
                and policy_run(r["policy"], runs, points) == name
                and policy_steps(r["policy"], points) is not None
                and (at is None or policy_steps(r["policy"], points) == at)]

    for name in runs:
        for scen in ("b", "a"):
            for preset in presets:
                pts = mine(name, scen, preset)
                if pts and name in forks:
                    source, fork_steps = forks[name]
                    pts = mine(source, scen, preset, at=fork_steps) + pts
                if pts:
                    out.append((name, scen, preset, sorted(pts, key=lambda pr: pr[0])))
    return out


@dataclasses.dataclass(kw_only=True)
class CurveSettings:
    """`cpgwalk curve`'s flags."""
    run: list[Path] = setting(help="a run folder (progress.csv); several for branches of one run", kind="repeatable")
    validation: list[Path] = setting(help="a `cpgwalk evaluate --results` file of the validated policies; repeat",
                                     kind="repeatable")
    point: list[str] = setting(help="a policy's step count, where its file's name does not give it (the first "
                               "run's); repeat", factory=list, kind="repeatable", metavar="STEPS=PATH")
    out: Path = setting(help="PNG file to write")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    add_settings_flags(ap, CurveSettings)


def run(args: argparse.Namespace) -> int:
    apply_defaults(args, CurveSettings)
    points = {}
    for spec in args.point:
        steps, sep, path = spec.partition("=")
        if not sep or not steps.isdigit():
            raise ValueError(f"--point {spec!r}: expected STEPS=PATH")
        points[path] = int(steps)
    names = [r.name for r in args.run]
    if len(set(names)) != len(names):
        raise ValueError(f"--run: two runs share a folder name ({names}); the validation rows name runs by folder")
    progress = {r.name: read_progress(r) for r in args.run}
    forks = {r.name: f for r in args.run if (f := fork_points(r, names))}
    rows = [r for path in args.validation for r in read_rows(path)]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(14, 4.5))
    palette = ["tab:blue", "tab:red", "tab:purple", "tab:orange", "tab:brown"]
    colour = {name: palette[i % len(palette)] for i, name in enumerate(names)}
    single = len(names) == 1
    for name, (steps, reward, length) in progress.items():
        # A branch's log repeats its source's rows up to the fork: drawn once, by the source.
        keep = steps * 1e6 > forks[name][1] if name in forks else np.ones(steps.shape, bool)
        ax0.plot(steps[keep], reward[keep], color=colour[name], lw=1.0 if not single else 1.2,
                 label="reward per episode" if single else name)
    if single:
        ax0b = ax0.twinx()
        steps, _, length = progress[names[0]]
        ax0b.plot(steps, length, color="tab:grey", lw=0.8, alpha=0.7, label="episode length")
        ax0b.set_ylabel("training episode length (s)")
    else:
        ax0.legend(loc="best", fontsize=8)
    ax0.set_xlabel("time steps (millions)")
    ax0.set_ylabel("training reward per episode (last 100 episodes)")
    ax0.set_title("training: " + ", ".join(names))
    ax0.grid(alpha=0.3)

    # Scenario by marker and line, run by colour (one run: (b) blue, (a) green), preset by
    # fill: a run that switched presets is validated under both at the switch.
    presets = sorted({r.get("physics_preset", "default") for r in rows}, key=lambda x: (x != "default", x))
    markers, lines = {"b": "o", "a": "s"}, {"b": "-", "a": "--"}
    found = series(rows, names, points, forks)
    for name, scen, preset, pts in found:
        x = np.array([p for p, _ in pts]) / 1e6
        y = np.array([r["mean_duration_s"] for _, r in pts])
        e = np.array([r["ci95_duration_s"] for _, r in pts])
        c = {"b": "tab:blue", "a": "tab:green"}[scen] if single else colour[name]
        hollow = len(presets) > 1 and preset != presets[-1]
        tag = (f"({scen})" if single else f"{name} ({scen})") + (f", {preset}" if len(presets) > 1 else "")
        ax1.errorbar(x, y, yerr=e, marker=markers[scen], ls=lines[scen], capsize=3, color=c,
                     mfc="white" if hollow else c, label=f"policy: {tag}")
    dashes = ["--", ":", "-.", (0, (5, 1))]
    for k, preset in enumerate(presets):
        for scen in ("b", "a"):
            base = [r for r in rows if r["policy"] == "baseline" and r["scenario"] == scen and r["force_n"] == 0
                    and r.get("physics_preset", "default") == preset]
            if base:
                tag = f"({scen})" + (f", {preset}" if len(presets) > 1 else "")
                ax1.axhline(base[0]["mean_duration_s"], ls=dashes[k % 4], color="grey" if scen == "b" else "black",
                            lw=1, label=f"baseline {tag}")
    right = max([p[0].max() for p in progress.values()] + [p / 1e6 for *_, pts in found for p, _ in pts])
    ax0.set_xlim(0, right * 1.03)
    ax1.set_xlim(0, right * 1.03)
    cap = max((r["cap_s"] for r in rows), default=None)
    ax1.set_yscale("log")
    ax1.set_xlabel("time steps (millions)")
    ax1.set_ylabel("validation episode duration (s), 0 N" + (f", cap {cap:g} s" if cap else ""))
    ax1.set_title("validation (seed %s, %s episodes)" % (rows[0]["seed"], rows[0]["episodes"]) if rows else "validation")
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, borderaxespad=0)  # off the data
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    for name, scen, preset, pts in found:
        for p, r in pts:
            print(f"{name:>10s} ({scen}) {preset:>10s} {p:>10d} steps: {r['mean_duration_s']:.1f} +- "
                  f"{r['ci95_duration_s']:.1f} s, r/t {r['reward_per_s']:.2f}, capped {r['capped']}/{r['episodes']}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk curve", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(ap)
    return run(ap.parse_args(argv))
