"""`cpgwalk report`: a study's runs (PPO, PPO+MSL, PPO+PSL, or recipes) compared on their
training logs.

    cpgwalk report --run ppo=DIR --run ppo=DIR ... --run ppo+psl=DIR \
        --steps 5000000 --out-dir docs/results/psl_study

Reads each run's progress.csv (a run longer than --steps is cut there, e.g. the long run
whose first 5M steps are PPO+PSL seed 1) and writes, into --out-dir:
- evolution.png: the paper's layout: reward per episode against steps, each run dotted,
  the mean over seeds solid, a band of the 95 % interval of that mean (Student t);
- report.md and report.json: reward per episode at 1M, 2M, 3M and 5M steps (mean and 95 %
  interval over seeds; Welch's t-test between methods, with Holm-Bonferroni adjusted p over
  all of them), the steps each run needs to reach --threshold (the reward per episode
  averaged over --smooth updates), the PSL z shares per million steps; with --symmetry
  (`cpgwalk symmetry`'s --out file), the symmetry measures per method, mean and
  95 % interval over the seeds' final policies; with --evaluation (a `cpgwalk evaluate
  --results` file of the final policies), their evaluated episode duration and reward per
  method (each policy is matched to the --run folder its path starts with).

The reward per episode of a progress row is the mean over the last 100 training episodes
(with exploration noise). "At S steps" is the mean of the rows in the last --smooth
updates up to S, so that one noisy row does not decide a cell.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from ..settings import setting
from ..settings_flags import add_settings_flags, apply_defaults
from .stats import holm, mean_ci, t_quantile_975, welch

COLOURS = {"ppo": "tab:green", "ppo+msl": "tab:red", "ppo+psl": "tab:blue"}
CHECKPOINTS = (1_000_000, 2_000_000, 3_000_000, 5_000_000)
Z_FIELDS = ("psl_z_below_1", "psl_z_1_to_cap", "psl_z_above_cap", "psl_active")


def symmetry_table(measures: dict) -> tuple[list[str], dict]:
    """Per method, over its policies: the action asymmetry on their own states and on the
    baseline's, the mean action norm beside it (the asymmetry's scale), and the gait's
    |left - right| step duration and length in the flat walk; the baseline's gait last."""
    fields = {
        "action asymmetry, own states": lambda r: r["action_asymmetry_own_states"]["mean"],
        "action norm, own states": lambda r: r["action_asymmetry_own_states"]["action_norm"],
        "action asymmetry, baseline's states": lambda r: r["action_asymmetry_baseline_states"]["mean"],
        "step duration abs(L - R) (ms)": lambda r: 1e3 * abs(r["gait_flat"]["step_duration_s"]["left_minus_right"]),
        "step length abs(L - R) (mm)": lambda r: 1e3 * abs(r["gait_flat"]["step_length_m"]["left_minus_right"]),
        "falls in the flat walk": lambda r: float(r["gait_flat"]["falls"]),
    }
    by_method: dict[str, list[dict]] = defaultdict(list)
    for row in measures["rows"]:
        by_method[row.get("algorithm", row["policy"])].append(row)
    lines = [f"Symmetry of the final policies (cpgwalk symmetry, seed {measures['seed']}; "
             "mean +- 95 % interval over seeds):", "",
             "| method | policies | " + " | ".join(fields) + " |", "|---|---|" + "---|" * len(fields)]
    summary: dict = {}
    for method, rows in by_method.items():
        cells = []
        for name, get in fields.items():
            try:
                vals = [get(r) for r in rows]
            except KeyError:  # the baseline has no action asymmetry (its actions are zero)
                cells.append("-")
                continue
            m, h = mean_ci(vals) if len(vals) > 1 else (vals[0], float("nan"))
            summary.setdefault(method, {})[name] = {"mean": m, "ci95": h, "values": vals}
            cells.append(f"{m:.3g} +- {h:.2g}" if len(vals) > 1 else f"{m:.3g}")
        lines.append(f"| {method.upper() if method != 'baseline' else 'baseline (engine alone)'} | {len(rows)} | "
                     + " | ".join(cells) + " |")
    return lines, summary


def evaluation_table(results_file: Path, runs: dict[str, list[str]]) -> tuple[list[str], dict]:
    """The evaluated rows of the final policies, grouped by the method whose run folder each
    policy lies in; per method and (scenario, force): mean over seeds of the mean episode
    duration and reward, 95 % interval over seeds, and Welch's test between methods."""
    folders = [(str(Path(f)), m) for m, fs in runs.items() for f in fs]
    records = [json.loads(line) for line in results_file.read_text().splitlines() if line.strip()]
    rows = [r["row"] for r in records if r.get("type") == "config"]
    cells: dict[tuple, dict[str, dict[str, list[float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    baseline: dict[tuple, dict] = {}
    for r in rows:
        key = (r["scenario"], r["force_n"])
        if r["policy"] == "baseline":
            baseline[key] = r
            continue
        method = next((m for f, m in folders if str(Path(r["policy"])).startswith(f + "/")), None)
        if method is None:
            raise SystemExit(f"{results_file}: policy {r['policy']!r} lies in none of the --run folders")
        cells[key][method]["duration"].append(r["mean_duration_s"])
        cells[key][method]["reward"].append(r["mean_reward"])
    header = next((r.get("settings", {}) for r in records if r.get("type") == "header"), {})
    lines = [f"The final policies evaluated (`{results_file.name}`: {header.get('episodes')} episodes each, "
             f"cap {header.get('cap_s'):g} s, noise {header.get('noise')}, seed {header.get('seed')}, physics "
             f"{header.get('physics_preset')}); mean over seeds of each policy's mean, +- 95 % interval over seeds:", "",
             "| scenario, force | method | policies | episode duration (s) | reward per episode |", "|---|---|---|---|---|"]
    summary: dict = {}
    for key in sorted(cells):
        label = f"({key[0]}) {key[1]:g} N"
        if key in baseline:
            b = baseline[key]
            lines.append(f"| {label} | baseline | 1 | {b['mean_duration_s']:.1f} +- {b['ci95_duration_s']:.1f} "
                         f"(over its episodes) | {b['mean_reward']:.2f} |")
        for method, v in cells[key].items():
            (dm, dh), (rm, rh) = mean_ci(v["duration"]), mean_ci(v["reward"])
            summary.setdefault(label, {})[method] = {"duration_s": v["duration"], "reward": v["reward"]}
            lines.append(f"| {label} | {method.upper()} | {len(v['duration'])} | {dm:.1f} +- {dh:.1f} | {rm:.2f} +- {rh:.2f} |")
        methods = list(cells[key])
        tests = []
        for i, a in enumerate(methods):
            for b in methods[i + 1:]:
                if len(cells[key][a]["duration"]) >= 2 and len(cells[key][b]["duration"]) >= 2:
                    t, p = welch(cells[key][a]["duration"], cells[key][b]["duration"])
                    summary[label][f"{a} vs {b}"] = {"t": t, "p": p}
                    tests.append(f"{a.upper()} vs {b.upper()} t = {t:+.2f}, p = {p:.3f}")
        if tests:
            lines.append(f"| {label} | Welch on the duration | | " + "; ".join(tests) + " | |")
    return lines, summary


def read_progress(run_dir: Path, max_steps: int) -> dict[str, np.ndarray]:
    path = run_dir / "progress.csv"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no progress log (is {run_dir} a run folder?)")
    with open(path, newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if int(r["steps"]) <= max_steps]
    if not rows:
        raise ValueError(f"{path}: no rows up to {max_steps} steps")
    return {k: np.array([float(r[k]) if r.get(k) not in (None, "") else np.nan for r in rows])
            for k in rows[0].keys()}


def value_at(p: dict[str, np.ndarray], steps: int, smooth: int) -> float:
    """Mean reward per episode over the last `smooth` rows at or before `steps` (nan if
    the run has not got there)."""
    idx = np.flatnonzero(p["steps"] <= steps)
    if idx.size == 0 or p["steps"][idx[-1]] < steps - 2 * (p["steps"][1] - p["steps"][0]):
        return float("nan")
    return float(np.nanmean(p["reward_per_episode"][idx[-smooth:]]))


def steps_to_reach(p: dict[str, np.ndarray], threshold: float, smooth: int) -> float:
    r = p["reward_per_episode"]
    avg = np.convolve(np.nan_to_num(r, nan=-np.inf), np.ones(smooth) / smooth, mode="valid")
    hit = np.flatnonzero(avg >= threshold)
    return float(p["steps"][hit[0] + smooth - 1]) if hit.size else float("nan")


def evolution_figure(runs: dict[str, list[tuple[str, dict]]], out: Path, title: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for method, items in runs.items():
        colour = COLOURS.get(method, None)
        n = min(len(p["steps"]) for _, p in items)
        steps = items[0][1]["steps"][:n]
        curves = np.stack([p["reward_per_episode"][:n] for _, p in items])
        for c in curves:
            ax.plot(steps / 1e6, c, ls=":", lw=0.9, color=colour)
        mean = curves.mean(0)
        ax.plot(steps / 1e6, mean, lw=2.0, color=colour, label=f"{method.upper()} ({len(items)} seeds)")
        if len(items) > 1:
            half = t_quantile_975(len(items) - 1) * curves.std(0, ddof=1) / math.sqrt(len(items))
            ax.fill_between(steps / 1e6, mean - half, mean + half, color=colour, alpha=0.15, lw=0)
    ax.set_xlabel("time steps (millions)")
    ax.set_ylabel("average reward per episode")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


@dataclasses.dataclass(kw_only=True)
class ReportSettings:
    """`cpgwalk report`'s flags."""
    run: list[str] = setting(help="one run: its method (ppo, ppo+msl, ppo+psl) and its folder; repeat",
                             kind="repeatable", metavar="METHOD=DIR")
    steps: int = setting(5_000_000, help="cut every run here")
    threshold: float = setting(4.0, help="reward per episode for the samples-needed column")
    smooth: int = setting(10, help="updates averaged for 'at S steps' and the threshold")
    title: str = setting("PPO, PPO+MSL, PPO+PSL on (b), 8 envs x 1,024 steps per update",
                         help="the title of evolution.png")
    symmetry: Path | None = setting(None, help="`cpgwalk symmetry --out` file: a table per method")
    evaluation: Path | None = setting(None, help="a cpgwalk evaluate --results file of the final policies")
    out_dir: Path = setting(help="the report's folder: report.md, report.json, evolution.png")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    add_settings_flags(ap, ReportSettings)


def run(args: argparse.Namespace) -> int:
    apply_defaults(args, ReportSettings)
    runs: dict[str, list[tuple[str, dict]]] = defaultdict(list)
    for spec in args.run:
        method, sep, folder = spec.partition("=")
        if not sep:
            raise ValueError(f"--run {spec!r}: expected METHOD=DIR")
        runs[method].append((folder, read_progress(Path(folder), args.steps)))
    for method, items in runs.items():
        grids = {float(p["steps"][1] - p["steps"][0]) for _, p in items if len(p["steps"]) > 1}
        if len(grids) > 1:
            raise ValueError(f"{method}: its runs collect different batches ({sorted(grids)} steps per update); "
                             "the mean over seeds needs one batch size per method")
    args.out_dir.mkdir(parents=True, exist_ok=True)
    evolution_figure(runs, args.out_dir / "evolution.png", args.title)

    report: dict = {"steps": args.steps, "threshold": args.threshold, "smooth_updates": args.smooth,
                    "runs": {m: [f for f, _ in items] for m, items in runs.items()},
                    "reached_steps": {}, "at": {}, "tests": {}, "z_shares": {}}
    lines = [f"Reward per episode (training, mean of the last 100 episodes, averaged over the last {args.smooth} "
             "updates), mean +- 95 % interval over seeds (Student t):", "",
             "| method | seeds | " + " | ".join(f"{s / 1e6:g}M" for s in CHECKPOINTS) +
             f" | steps to reach {args.threshold:g} |", "|---|---|" + "---|" * (len(CHECKPOINTS) + 1)]
    for method, items in runs.items():
        cells = []
        for s in CHECKPOINTS:
            vals = [value_at(p, s, args.smooth) for _, p in items]
            vals = [v for v in vals if np.isfinite(v)]
            report["at"].setdefault(method, {})[s] = vals
            m, h = mean_ci(vals) if vals else (float("nan"), float("nan"))
            cells.append("-" if not vals else f"{m:.2f} ({len(vals)}, no interval)" if len(vals) == 1
                         else f"{m:.2f} +- {h:.2f} ({len(vals)})")
        reach = [steps_to_reach(p, args.threshold, args.smooth) for _, p in items]
        report["reached_steps"][method] = reach
        got = [r for r in reach if np.isfinite(r)]
        if got:
            m, h = mean_ci(got)
            spread = f" +- {h / 1e6:.2f}M" if len(got) > 1 else ""
            reach_cell = f"{m / 1e6:.2f}M{spread} ({len(got)} of {len(reach)})"
        else:
            reach_cell = f"not reached (0 of {len(reach)})"
        lines.append(f"| {method.upper()} | {len(items)} | " + " | ".join(cells) + f" | {reach_cell} |")
    methods = list(runs)
    pairs = [(a, b) for i, a in enumerate(methods) for b in methods[i + 1:]]
    for a, b in pairs:
        for s in CHECKPOINTS:
            va, vb = report["at"][a][s], report["at"][b][s]
            if len(va) >= 2 and len(vb) >= 2:
                t, p = welch(va, vb)
                report["tests"].setdefault(f"{a} vs {b}", {})[s] = {"t": t, "p": p}
    family = [(pair, s) for pair, by_steps in report["tests"].items() for s in by_steps
              if np.isfinite(by_steps[s]["p"])]
    for (pair, s), q in zip(family, holm([report["tests"][pair][s]["p"] for pair, s in family])):
        report["tests"][pair][s]["p_holm"] = q
    lines += ["", f"Welch's t-test on the reward per episode (two-sided p; in brackets Holm-Bonferroni over all "
              f"{len(family)} tests, significant at a family-wise 0.05 where below 0.05):", "",
              "| pair | " + " | ".join(f"{s / 1e6:g}M" for s in CHECKPOINTS) + " |", "|---|" + "---|" * len(CHECKPOINTS)]
    for a, b in pairs:
        cells = []
        for s in CHECKPOINTS:
            r = report["tests"].get(f"{a} vs {b}", {}).get(s)
            if r is None:
                cells.append("-")
            elif "p_holm" in r:
                cells.append(f"t = {r['t']:+.2f}, p = {r['p']:.3f} ({r['p_holm']:.3f})")
            else:
                cells.append(f"t = {r['t']:+.2f}, p = {r['p']:.3f}")
        lines.append(f"| {a.upper()} vs {b.upper()} | " + " | ".join(cells) + " |")
    psl = [p for _, p in runs.get("ppo+psl", [])]
    if psl and "psl_z_below_1" in psl[0]:
        lines += ["", "PSL: where the samples fall (update means, averaged over each million steps and over seeds):", "",
                  "| steps | z < 1 | 1 <= z < 1 + eps | z >= 1 + eps | terms with a gradient |", "|---|---|---|---|---|"]
        for lo in range(0, args.steps, 1_000_000):
            shares = []
            for f in Z_FIELDS:
                window = [p[f][(p["steps"] > lo) & (p["steps"] <= lo + 1_000_000)] for p in psl]
                v = [float(np.mean(w[np.isfinite(w)])) for w in window if np.isfinite(w).any()]
                shares.append(float(np.mean(v)) if v else float("nan"))
            report["z_shares"][f"{lo // 1_000_000}-{lo // 1_000_000 + 1}M"] = dict(zip(Z_FIELDS, shares))
            lines.append(f"| {lo / 1e6:g}-{lo / 1e6 + 1:g}M | " + " | ".join(f"{100 * x:.0f} %" for x in shares) + " |")
    if args.evaluation:
        eval_lines, report["evaluation"] = evaluation_table(args.evaluation, report["runs"])
        lines += [""] + eval_lines
    if args.symmetry:
        sym_lines, report["symmetry"] = symmetry_table(json.loads(args.symmetry.read_text()))
        lines += [""] + sym_lines
    (args.out_dir / "report.md").write_text("\n".join(lines) + "\n")
    (args.out_dir / "report.json").write_text(json.dumps(report, indent=1, default=float) + "\n")
    print("\n".join(lines))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk report", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(ap)
    return run(ap.parse_args(argv))
