"""`cpgwalk compare-tables`: two `cpgwalk evaluate --json` outputs compared cell by cell.

For each (policy, scenario, force) present in both and each figure (mean duration,
reward per second) it prints the cells where the second table's mean lies outside the
first's 95 % interval, or where a two-sample z test (|z| > 1.96, normal approximation
with both intervals) says the two differ, and a count of each. Chaotic contact dynamics
make any change of the physics a new sample of episodes, like another seed, so the
two-sample count is the one to read; comparing two seeds of the same physics tells how
many cells to expect by chance.

    cpgwalk compare-tables A.json B.json [POLICY]
"""
from __future__ import annotations

import argparse
import json
import math

FIGURES = (("mean_duration_s", "ci95_duration_s"), ("reward_per_s", "ci95_reward_per_s"))


def rows(path: str) -> dict:
    with open(path) as f:
        d = json.load(f)
    d = d["rows"] if isinstance(d, dict) else d
    return {(r["policy"], r["scenario"], r["force_n"]): r for r in d}


def compare(a: dict, b: dict, policy: str | None = None) -> dict:
    counts = {"numbers": 0, "identical": 0, "outside_first_ci": 0, "two_sample_significant": 0}
    for key in sorted(set(a) & set(b)):
        if policy and key[0] != policy:
            continue
        for mean, ci in FIGURES:
            x, y = a[key], b[key]
            counts["numbers"] += 1
            counts["identical"] += x[mean] == y[mean]
            outside = abs(y[mean] - x[mean]) > (x[ci] or 0.0) + 1e-12
            se = math.hypot((x[ci] or 0.0) / 1.96, (y[ci] or 0.0) / 1.96)
            z = (y[mean] - x[mean]) / se if se > 0 else 0.0
            counts["outside_first_ci"] += outside
            counts["two_sample_significant"] += abs(z) > 1.96
            if outside or abs(z) > 1.96:
                print(f"  {key} {mean}: {x[mean]:.3f} ± {x[ci] or 0:.3f} -> {y[mean]:.3f} ± {y[ci] or 0:.3f}  "
                      f"z = {z:+.2f}")
    return counts


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("first", help="`cpgwalk evaluate --json` output: the reference")
    ap.add_argument("second", help="`cpgwalk evaluate --json` output: compared with the first")
    ap.add_argument("policy", nargs="?", help="only this policy's cells (e.g. baseline)")


def run(args: argparse.Namespace) -> int:
    a, b = rows(args.first), rows(args.second)  # both read before anything is printed
    c = compare(a, b, args.policy)
    print(f"{c['numbers']} numbers: {c['identical']} identical, {c['outside_first_ci']} outside the first's "
          f"95 % interval, {c['two_sample_significant']} with |z| > 1.96 (two-sample)")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk compare-tables", description=__doc__.split("\n\n")[0])
    add_arguments(ap)
    return run(ap.parse_args(argv))
