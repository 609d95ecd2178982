"""`cpgwalk compare`: policies cell by cell from the episodes of `cpgwalk evaluate
--results` files, with the tests behind the studies' claims about them.

Every (scenario, force) cell found in the files gets one line per policy: episodes, mean
duration +- 95 % (normal approximation, as Table I), median duration, reward per second
+- 95 %, falls; and against the reference policy, two-sided p-values of Welch's t-test on
the durations and on the reward rates, and of Fisher's exact test on falls against
episodes that reached the cap (only where some episode of the two reached it).

    cpgwalk compare --reference policy_20070400 FILE.jsonl [FILE.jsonl ...]

Below the cells, one line per policy sums it up against the reference over the cells both
were measured in: cells where it lasts longer / shorter on average (cells where both reach
the cap in every episode count as ties), the two-sided sign test on those, the geometric mean
of the ratio of mean durations, and its falls on flat ground (a) at 0 N. The shipping rule
of the long run reads off it: no fall on (a) at 0 N (the engine alone walks all 20), then the
highest geometric mean over the full set of cells.

--reference picks the policy whose name contains the string (one policy must match).
A policy is its file's bytes: a name that the files give to different bytes (a shipped
name whose file was replaced) is two policies, NAME@ and the start of each one's sha256.
The files must share their result-affecting settings (robot, seed, cap, noise, physics...):
episodes of different settings are not samples of one cell. The engine's step adjustment is
the exception: it is part of what is compared, so a policy run with it is another line,
NAME+step adjustment GAIN/DEADBAND (the same bytes with and without it, on the same episodes'
seeds). A --reference string that is a policy's whole label picks that one.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

from ..envs.batched import STEP_ADJUSTMENT_FIELDS
from ..robots import DEFAULT_ROBOT
from ..settings import setting
from ..settings_flags import add_settings_flags, apply_defaults
from .stats import fisher_exact, sign_test, welch

Z95 = 1.96
SETTINGS_THAT_MATTER = ("noise", "cap_s", "seed", "push_interval_s", "push_duration_s", "physics_preset",
                        "num_envs", "chunk_episodes")


def _engine_label(settings: dict) -> str:
    """'' for the paper's engine; '+step adjustment G/D' for a file run with the adjustment."""
    gain, _, deadband = (settings.get(k) for k in STEP_ADJUSTMENT_FIELDS)
    return f"+step adjustment {gain:g}/{deadband:g}" if gain else ""


def read_episodes(paths: list[str]) -> tuple[dict, dict]:
    """{(scenario, force): {policy: [episode, ...]}} from the files, each episode once
    (a resumed file holds no chunk twice; two files may both hold the baseline's), and
    the shared settings. A policy is its file's bytes: a name that two files give to
    different bytes (a shipped name whose file was replaced) is two policies, each labelled
    with the start of its sha256."""
    cells: dict = {}
    seen: set = set()
    shared: dict | None = None
    records = []
    for path in paths:
        lines = Path(path).read_text().splitlines()
        if not lines:
            raise ValueError(f"{path}: empty, not a cpgwalk evaluation results file")
        header = json.loads(lines[0])
        if header.get("type") != "header":
            raise ValueError(f"{path}: first line is not a results header (a `cpgwalk evaluate --results` file?)")
        settings = {k: header["settings"].get(k) for k in SETTINGS_THAT_MATTER}
        settings["robot"] = header["settings"].get("robot", DEFAULT_ROBOT)  # a file without one is COMAN's
        if shared is None:
            shared = settings
        elif settings != shared:
            diff = {k: (shared[k], settings[k]) for k in settings if settings[k] != shared[k]}
            raise ValueError(f"{path}: other settings than {paths[0]} ({diff}): not one sample per cell")
        engine = _engine_label(header["settings"])
        records += [(engine, rec) for rec in map(json.loads, lines[1:]) if rec.get("type") == "chunk"]
    digests: dict[str, set] = {}
    for _, rec in records:
        digests.setdefault(rec["policy"], set()).add(rec["policy_sha256"])
    for engine, rec in records:
        name = rec["policy"]
        label = (name if len(digests[name]) == 1 else f"{name}@{rec['policy_sha256'][:8]}") + engine
        for e in rec["episodes"]:
            key = (rec["policy_sha256"], engine, rec["scenario"], rec["force_n"], e["index"])
            if key in seen:
                continue
            seen.add(key)
            cells.setdefault((rec["scenario"], rec["force_n"]), {}).setdefault(label, []).append(e)
    return cells, shared or {}


def _mean_ci(values: list[float]) -> tuple[float, float]:
    n = len(values)
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else 0.0
    return m, Z95 * s / math.sqrt(n)


def _median(values: list[float]) -> float:
    v = sorted(values)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def _p(p: float) -> str:
    return "-" if math.isnan(p) else f"{p:.3f}"


def _reference(cells: dict, reference: str) -> str:
    """The policy the string names whole, else the one policy whose name contains it."""
    policies = sorted({p for by_policy in cells.values() for p in by_policy})
    if reference in policies:
        return reference
    matches = [p for p in policies if reference in p]
    if len(matches) != 1:
        raise ValueError(f"--reference {reference!r} matches {len(matches)} policies ({matches or 'none'}) "
                         f"of {policies}; give a string that names one")
    return matches[0]


def compare(cells: dict, reference: str) -> str:
    ref = _reference(cells, reference)
    lines = ["| cell | policy | n | t (s) | median t | r/t | falls | p (t) | p (r/t) | p (falls) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for (scenario, force), by_policy in sorted(cells.items()):
        for policy in sorted(by_policy, key=lambda p: (p != ref, p)):
            eps = by_policy[policy]
            t = [e["duration_s"] for e in eps]
            rt = [e["reward"] / e["duration_s"] for e in eps]
            falls = sum(not e["capped"] for e in eps)
            (tm, tc), (rm, rc) = _mean_ci(t), _mean_ci(rt)
            tests = ["(reference)", "", ""]
            if policy != ref and ref in by_policy:
                r_eps = by_policy[ref]
                r_falls = sum(not e["capped"] for e in r_eps)
                p_falls = float("nan")
                if falls < len(eps) or r_falls < len(r_eps):
                    p_falls = fisher_exact(falls, len(eps) - falls, r_falls, len(r_eps) - r_falls)
                tests = [_p(welch(t, [e["duration_s"] for e in r_eps])[1]),
                         _p(welch(rt, [e["reward"] / e["duration_s"] for e in r_eps])[1]), _p(p_falls)]
            lines.append(f"| ({scenario}) {force:g} N | {policy} | {len(eps)} | {tm:.1f} +- {tc:.1f} | "
                         f"{_median(t):.1f} | {rm:.2f} +- {rc:.2f} | {falls} | " + " | ".join(tests) + " |")
    return "\n".join(lines)


def summarize(cells: dict, reference: str) -> str:
    """One line per policy against the reference (see the module's docstring)."""
    ref = _reference(cells, reference)
    policies = sorted({p for by_policy in cells.values() for p in by_policy} - {ref})
    lines = ["| policy | cells | longer | shorter | sign test p | geometric mean of t / t(reference) | (a) 0 N falls |",
             "|---|---|---|---|---|---|---|"]
    for policy in policies:
        wins = losses = shared = 0
        log_ratio = 0.0
        for by_policy in cells.values():
            if policy not in by_policy or ref not in by_policy:
                continue
            shared += 1
            t, t_ref = (sum(e["duration_s"] for e in eps) / len(eps) for eps in (by_policy[policy], by_policy[ref]))
            log_ratio += math.log(t / t_ref)
            wins += t > t_ref
            losses += t < t_ref
        flat = cells.get(("a", 0), {}).get(policy)
        flat_falls = "-" if flat is None else f"{sum(not e['capped'] for e in flat)} of {len(flat)}"
        gmean = f"{math.exp(log_ratio / shared):.2f}" if shared else "-"
        lines.append(f"| {policy} | {shared} | {wins} | {losses} | {_p(sign_test(wins, losses))} | {gmean} | "
                     f"{flat_falls} |")
    return "\n".join(lines)


@dataclasses.dataclass
class CompareSettings:
    """`cpgwalk compare`'s flags (its files are positional)."""
    reference: str = setting(help="a string naming the reference policy, e.g. policy_20070400")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    add_settings_flags(ap, CompareSettings)
    ap.add_argument("files", nargs="+", help="`cpgwalk evaluate --results` files")


def run(args: argparse.Namespace) -> int:
    apply_defaults(args, CompareSettings)
    try:
        cells, settings = read_episodes(args.files)
        print(compare(cells, args.reference))
        print()
        print(summarize(cells, args.reference))
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"cpgwalk compare: error: {e}", file=sys.stderr)
        return 2
    print(f"\nsettings: {settings}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk compare", description=__doc__.split("\n\n")[0])
    add_arguments(ap)
    return run(ap.parse_args(argv))
