"""`cpgwalk demo`: COMAN holding the walk engine's standing pose in a scenario (a physics check)."""
from __future__ import annotations

import time

import numpy as np

from .. import World


def stand_summary(scenario: str, seconds: float, seed: int) -> dict:
    """Simulates COMAN holding its nominal pose and summarises what happened."""
    world = World(scenario, seed)
    start = world.base_state()["position_m"]
    steps = int(round(seconds / world.time_step_s))
    t0 = time.perf_counter()
    world.step(steps)
    wall = time.perf_counter() - t0
    end = world.base_state()["position_m"]
    s = world.sensors()
    q = world.joint_positions
    return {
        "scenario": world.scenario,
        "seed": seed,
        "sim_seconds": world.time_s,
        "physics_steps": world.step_count,
        "time_step_s": world.time_step_s,
        "wall_seconds": wall,
        "real_time_factor": world.time_s / wall if wall > 0 else None,
        "base_start_m": start.tolist(),
        "base_end_m": end.tolist(),
        "base_moved_m": float(np.linalg.norm(end - start)),
        "foot_force_z_n": [float(s["right_foot"]["force_world_n"][2]),
                           float(s["left_foot"]["force_world_n"][2])],
        "within_joint_limits": bool(np.all(q >= world.lower_limits - 1e-3)
                                    and np.all(q <= world.upper_limits + 1e-3)),
        "touching_water": world.touching_water(),
        "diverged": world.diverged,
    }
