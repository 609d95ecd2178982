"""`cpgwalk demo`: COMAN holding its standing pose in a scenario, summarized in a few
sentences (as JSON with --json)."""
from __future__ import annotations

import argparse
import json
from dataclasses import dataclass

from ..envs.shared_settings import json_output, scenario, seconds, seed
from .flags import add_settings_flags, apply_defaults


@dataclass
class DemoCommand:
    scenario: str = scenario("a")
    seconds: float = seconds(10.0, of="of standing")
    seed: int = seed(0, of="the scenario (terrain)")
    json: bool = json_output()


def human_summary(s: dict) -> str:
    ok = "within its joint limits" if s["within_joint_limits"] else "OUTSIDE its joint limits"
    end = "The simulation diverged." if s["diverged"] else (
        f"Its base moved {100 * s['base_moved_m']:.1f} cm; it stayed {ok}"
        + (" and touched water." if s["touching_water"] else "."))
    rtf = f", {s['real_time_factor']:.1f}x real time" if s["real_time_factor"] else ""
    return (f"COMAN stood in scenario {s['scenario']} (seed {s['seed']}) for {s['sim_seconds']:g} simulated s "
            f"({s['physics_steps']:,} physics steps in {s['wall_seconds']:.2f} s{rtf}).\n{end}\n"
            f"Foot forces (vertical, N): right {s['foot_force_z_n'][0]:.0f}, left {s['foot_force_z_n'][1]:.0f}.")


def _demo(args: argparse.Namespace) -> int:
    from ..bench.stand import stand_summary
    apply_defaults(args, DemoCommand)
    summary = stand_summary(args.scenario, args.seconds, args.seed)
    print(json.dumps(summary, indent=2) if args.json else human_summary(summary))
    return 0


def add_commands(sub) -> None:
    d = sub.add_parser("demo", help="simulate COMAN standing in a scenario and print a summary")
    add_settings_flags(d, DemoCommand)
    d.set_defaults(func=_demo)
