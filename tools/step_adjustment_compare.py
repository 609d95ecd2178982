"""The same policies' episodes with and without the engine's step adjustment, cell by cell:
mean duration +- 95 %, the ratio and Welch's p (docs/results/step_adjustment/README.md).

    python tools/step_adjustment_compare.py OFF.jsonl ON.jsonl [--policy robust baseline]

Both files are `cpgwalk evaluate --results` files of the same seed and protocol; a policy is
matched by name and sha256, so the same bytes are compared. (`cpgwalk compare` compares
policies under one set of settings; the adjustment is a setting of the engine.)"""
from __future__ import annotations

import argparse
import json
import math
from collections import defaultdict

from scipy import stats


def episodes(path: str) -> tuple[dict, dict]:
    header, cells = None, defaultdict(list)
    with open(path) as f:
        for line in f:
            rec = json.loads(line)
            if rec.get("type") == "header":
                header = rec["settings"]
            elif rec.get("type") == "chunk":
                key = (rec["policy"], rec["policy_sha256"], rec["scenario"], float(rec["force_n"]))
                cells[key] += [e["duration_s"] for e in rec["episodes"]]
    if header is None:
        raise SystemExit(f"{path}: no header line: not a cpgwalk evaluate results file")
    return header, cells


def mean_ci(v: list[float]) -> str:
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return f"{m:.1f} +- {1.96 * s / math.sqrt(len(v)):.1f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("off")
    ap.add_argument("on")
    ap.add_argument("--policy", nargs="+", default=None, help="policy names to compare (default: all in both)")
    args = ap.parse_args()
    h_off, off = episodes(args.off)
    h_on, on = episodes(args.on)
    shared = {k: v for k, v in h_off.items() if not k.startswith("step_adjustment")}
    other = {k: v for k, v in h_on.items() if not k.startswith("step_adjustment")}
    if shared != other:
        raise SystemExit(f"the files differ in more than the step adjustment: {shared} against {other}")
    setting = {k: v for k, v in h_on.items() if k.startswith("step_adjustment")}
    print(f"step adjustment {setting or 'off'} against off; {shared}\n")
    print("| policy | cell | n off | t off (s) | n on | t on (s) | on / off | Welch p |")
    print("|---|---|---|---|---|---|---|---|")
    ratios = defaultdict(list)
    for key in sorted(set(off) & set(on)):
        name, _, scenario, force = key
        if args.policy and name not in args.policy:
            continue
        a, b = off[key], on[key]
        p = stats.ttest_ind(b, a, equal_var=False).pvalue if len(a) > 1 and len(b) > 1 else float("nan")
        r = (sum(b) / len(b)) / (sum(a) / len(a))
        ratios[name].append(r)
        print(f"| {name} | ({scenario}) {force:g} N | {len(a)} | {mean_ci(a)} | {len(b)} | {mean_ci(b)} | "
              f"{r:.2f} | {p:.3g} |")
    print()
    for name, rs in ratios.items():
        longer = sum(r > 1 for r in rs)
        sign = stats.binomtest(longer, len(rs)).pvalue if rs else float("nan")
        g = math.exp(sum(math.log(r) for r in rs) / len(rs))
        print(f"{name}: {len(rs)} cells, {longer} longer with the adjustment, sign test p = {sign:.3g}, "
              f"geometric mean {g:.2f}")


if __name__ == "__main__":
    main()
