"""Issue 27's collision census: which pairs Bullet holds in its broadphase, tests in the
narrow phase and finds touching in the learning env, and which touch when an episode ends
by a non-foot contact (the fall rule, docs/simulation.md). A measurement, not a test.

    python tools/collision_pairs.py [--seconds 120] [--scenarios a b c d] [--force 300] \
        [--noise 0.1] [--residuals 0.3] [--physics default] [--json out.json]

One env per scenario, random residual actions (uniform in +-residuals) and pushes, reset
at every episode end; the pairs are read after every control step (where the fall rule
looks), so a figure is a fraction of control steps.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from cpgwalk import _core, coman_urdf


def census(scenario: str, args: argparse.Namespace) -> dict:
    return _core.collision_census(scenario, coman_urdf(), args.seconds, args.seed, args.residuals, args.force,
                                  args.noise, args.physics)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--seconds", type=float, default=120.0, help="simulated seconds per scenario")
    p.add_argument("--scenarios", nargs="+", default=["a", "b", "c", "d"])
    p.add_argument("--force", type=float, default=300.0, help="push force (N) every 4 s")
    p.add_argument("--noise", type=float, default=0.1)
    p.add_argument("--residuals", type=float, default=0.3, help="half-width of the random residual actions")
    p.add_argument("--physics", default="default")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="also write every tally here")
    args = p.parse_args(argv)
    out = {"settings": vars(args), "scenarios": {}}
    for s in args.scenarios:
        r = census(s, args)
        out["scenarios"][s] = r
        n = r["control_steps"]
        print(f"scenario {s}: {n} control steps, {r['episodes_ended']} episode ends {r['ends']}")
        print(f"  {'pair':58s} {'broadphase':>10s} {'tested':>7s} {'touching':>8s} {'pts/touch':>9s} {'at falls':>8s}")
        for t in r["pairs"]:
            pts = t["points"] / t["touching"] if t["touching"] else 0.0
            print(f"  {t['a'] + ' - ' + t['b']:58s} {100 * t['overlapping'] / n:9.1f}% {100 * t['tested'] / n:6.1f}% "
                  f"{100 * t['touching'] / n:7.2f}% {pts:9.2f} {t['at_contact_falls']:8d}")
        tested = sum(t["tested"] for t in r["pairs"]) / n
        useful = sum(t["tested"] for t in r["pairs"] if t["touching"]) / n
        print(f"  narrow-phase tests per control step: {tested:.1f}, of them on pairs that ever touch: {useful:.1f}")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
