"""Where a walk's distance comes from, step by step (a measurement behind
docs/results/icub_walk_5min/README.md, not part of the package).

Reads the CSV of the build tree's cpgwalk-footholds (one row per engine update) and prints,
over the steps that start after --from seconds, means per step of:

- the support sole's advance in the world against the engine's plan (which feet follow);
- the support sole's slip in the world while it supports (x, y, yaw);
- the swing sole at its landing, in the support sole's frame, four ways: the engine's plan,
  the leg FK of the joint targets, the FK of the measured joint angles, the world poses
  (plan -> targets: the IK; targets -> measured: the servos' tracking error; measured ->
  world: the FK's error);
- each leg joint's share of that tracking error in x (its own error alone).

    build/ctest/cpp/sim/apps/cpgwalk-footholds --robot icub --vx 0.2 --seconds 30 > fwd.csv
    python tools/foothold_budget.py fwd.csv
"""
import argparse

import numpy as np

ROLES = ("HipSag", "HipLat", "HipYaw", "KneeSag", "AnkLat", "AnkSag")


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--from", dest="t_from", type=float, default=10.0,
                    help="steps starting before this time (s) are left out (the command filter's ramp)")
    a = ap.parse_args()
    d = np.genfromtxt(a.csv, delimiter=",", names=True)
    t = d["t_s"]
    starts = np.flatnonzero(d["step_started"] > 0)
    # A step runs from its start to the update before the next one; its support is fixed.
    steps = [(i, j) for i, j in zip(starts[:-1], starts[1:]) if t[i] >= a.t_from]
    if len(steps) < 2:
        raise SystemExit("fewer than two whole steps after --from")
    sup = ["r" if d["support"][i] == 0 else "l" for i, _ in steps]
    last = np.array([j - 1 for _, j in steps])
    first = np.array([i for i, _ in steps])

    # Support soles: consecutive steps stand on alternating feet, so the advance of the
    # support sole from one step to the next is one foothold's worth.
    x = np.array([d[s + "_x"][i] for s, i in zip(sup, first)])
    y = np.array([d[s + "_y"][i] for s, i in zip(sup, first)])
    rx = np.array([d[s + "_ref_x"][i] for s, i in zip(sup, first)])
    ry = np.array([d[s + "_ref_y"][i] for s, i in zip(sup, first)])
    print(f"{len(steps)} steps from {t[first[0]]:.2f} s, mean duration {np.mean(t[last + 1] - t[first]):.4f} s")
    print(f"support sole advance per step (world): x {np.mean(np.diff(x)) * 1e3:8.2f} mm, "
          f"y {np.mean(np.diff(y)) * 1e3:8.2f} mm   plan: x {np.mean(np.diff(rx)) * 1e3:8.2f} mm, "
          f"y {np.mean(np.diff(ry)) * 1e3:8.2f} mm")

    slip = np.array([[d[s + "_x"][j] - d[s + "_x"][i], d[s + "_y"][j] - d[s + "_y"][i],
                      wrap(d[s + "_yaw"][j] - d[s + "_yaw"][i])] for s, (i, j) in zip(sup, zip(first, last))])
    print(f"support sole slip per step (world): x {slip[:, 0].mean() * 1e3:7.2f} mm, y {slip[:, 1].mean() * 1e3:7.2f} mm, "
          f"yaw {slip[:, 2].mean() * 1e3:7.2f} mrad")

    # Landing, in the support sole's frame. y alternates in sign with the support foot:
    # signed towards the swing side here.
    side = np.array([1.0 if s == "r" else -1.0 for s in sup])
    print("swing sole at landing (support frame; y towards the swing side):")
    print(f"  {'':10s} {'x mm':>9s} {'y mm':>9s} {'z mm':>9s} {'yaw mrad':>9s}")
    for name in ("plan", "target", "measured", "world"):
        xs = d["rel_" + name + "_x"][last] * 1e3
        ys = side * d["rel_" + name + "_y"][last] * 1e3
        zs = d["rel_" + name + "_z"][last] * 1e3 if name != "plan" else np.full(len(last), np.nan)
        yaws = d["rel_" + name + "_yaw"][last] * 1e3
        print(f"  {name:10s} {xs.mean():9.2f} {ys.mean():9.2f} {np.nanmean(zs) if name != 'plan' else float('nan'):9.2f} "
              f"{yaws.mean():9.2f}")
    print("each joint's tracking error alone, x at landing (mm):")
    for leg, label in (("sup", "support leg"), ("sw", "swing leg")):
        parts = "  ".join(f"{r} {d[leg + r + '_dx'][last].mean() * 1e3:6.2f}" for r in ROLES)
        print(f"  {label:11s} {parts}")


if __name__ == "__main__":
    main()
