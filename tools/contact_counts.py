"""One-off script (a measurement behind docs/physics_speed.md, not part of the package).

Contact points per physics step while COMAN walks forward (the engine alone, 0.15 m/s,
6 s after 1 s standing, seed 3), by scenario and physics preset: how many rows Bullet's
solver gets (three per point). Writes the means as JSON to the path given (default stdout).

    python tools/contact_counts.py docs/results/benchmarks/2026-12-16/contact_counts.json
"""
import json
import sys

import numpy as np

import cpgwalk
out = {}
for preset in ("default", "dt200_rows"):
    for scen in "abcd":
        world = cpgwalk.World(scen, 3, physics_preset=preset)
        ctl = cpgwalk.WalkController(world)
        for _ in range(200): ctl.step()  # 1 s standing
        ctl.engine.set_command(cpgwalk.command_from_velocity(0.15, 0.0, 0.0, 0.3))
        ctl.engine.set_walking(True)
        rows = []
        for _ in range(1200):  # 6 s walking
            ctl.step()
            rows.append(world.contact_counts())
        keys = rows[0].keys()
        out[f"{preset}/{scen}"] = {k: round(float(np.mean([r[k] for r in rows])), 2) for k in keys}
        print(preset, scen, out[f"{preset}/{scen}"], file=sys.stderr)
text = json.dumps(out, indent=1)
if len(sys.argv) > 1:
    open(sys.argv[1], "w").write(text + "\n")
else:
    print(text)
