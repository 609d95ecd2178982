"""Runs the walk engine alone (no physics) and records what it outputs and plans, step by
step: the data behind the trajectory figure and the engine tests.

The engine is fed a robot that tracks it perfectly and senses nothing: zero attitude and
zero foot forces (so no early touchdown ends a swing).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _core

#: The command filter moves 20 % of the way per step (gain 0.2), so after n steps the
#: command is (1 - 0.8^n) of the target: 30 warm-up steps leave 0.8^30 = 0.12 % to go,
#: and the recorded steps walk at the commanded speed.
WARMUP_STEPS = 30


@dataclass
class StepRecord:
    """One recorded step: its plan and when it began (s, trace time)."""
    plan: _core.StepPlan
    start_s: float

    @property
    def swing_foot(self) -> _core.Foot:
        return _core.Foot.LEFT if self.plan.support_foot == _core.Foot.RIGHT else _core.Foot.RIGHT


@dataclass
class WalkTrace:
    """Engine outputs sampled every dt_s over the recorded steps. Positions are in the
    plan frame (m) shifted so that the origin is the midpoint of the feet when the first
    recorded step began; times start at 0 with that step."""
    command: _core.WalkCommand
    dt_s: float
    origin: np.ndarray                 # (2,) plan-frame position subtracted from x, y (m)
    t_s: np.ndarray                    # (n,)
    com_m: np.ndarray                  # (n, 2)
    zmp_m: np.ndarray                  # (n, 2)
    right_foot: np.ndarray             # (n, 4): x (m), y (m), z (m), yaw (rad)
    left_foot: np.ndarray              # (n, 4)
    arm_rad: np.ndarray                # (n, 2): right, left shoulder-pitch swing (rad)
    steps: list[StepRecord] = field(default_factory=list)

    @property
    def duration_s(self) -> float:
        return sum(s.plan.duration_s for s in self.steps)

    def mean_com_velocity_mps(self) -> np.ndarray:
        """COM displacement over the recorded steps divided by their duration (plan frame)."""
        end = self.steps[-1]
        last = end.plan.support.compose(_core.Pose2(end.plan.com_x.value(end.plan.duration_s),
                                                    end.plan.com_y.value(end.plan.duration_s)))
        first = self.steps[0].plan
        start = first.support.compose(_core.Pose2(first.com_x.value(0.0), first.com_y.value(0.0)))
        return (last.position() - start.position()) / self.duration_s


def _foot_row(ref: _core.FootReference) -> list[float]:
    return [ref.pose.x_m, ref.pose.y_m, ref.z_m, ref.pose.yaw_rad]


def trace_walk(vx_mps: float, vy_mps: float, vtheta_rad_s: float, steps: int = 4,
               warmup_steps: int = WARMUP_STEPS, dt_s: float = _core.ENGINE_UPDATE_PERIOD_S,
               duration_s: float | None = None) -> WalkTrace:
    """Walks `warmup_steps` steps to let the command filter settle, then records `steps`
    steps. `duration_s` is the step duration (default: the engine's, 0.3 s)."""
    if steps < 1 or warmup_steps < 0:
        raise ValueError("steps must be >= 1 and warmup_steps >= 0")
    if not dt_s > 0:
        raise ValueError(f"dt_s must be positive, got {dt_s}")
    duration = _core.WalkCommand().duration_s if duration_s is None else duration_s
    command = _core.command_from_velocity(vx_mps, vy_mps, vtheta_rad_s, duration)
    violation = _core.command_limit_violation(command)
    if violation:
        raise ValueError(f"velocity ({vx_mps}, {vy_mps}, {vtheta_rad_s}) needs a command out of the "
                         f"engine's limits: {violation}")
    engine = _core.WalkEngine()
    engine.set_command(command)
    engine.set_walking(True)
    arm_rest = _core.upper_body_pose()
    r_sh, l_sh = _core.JOINT_NAMES.index("RShSag"), _core.JOINT_NAMES.index("LShSag")

    first, last = warmup_steps + 1, warmup_steps + steps  # engine step numbers to record
    records: list[StepRecord] = []
    rows: list[tuple] = []
    origin = None
    t = 0.0
    max_updates = int(np.ceil((last + 2) * 0.6 / dt_s)) + 10  # longest step 0.5 s, plus Idle
    for _ in range(max_updates):
        out = engine.update(dt_s)
        t += dt_s
        if out.step_started and out.steps > last:
            break
        if out.steps < first:
            continue
        if out.step_started:
            plan = engine.step_plan
            if origin is None:
                origin = _core.midpoint(plan.support, plan.swing_start).position()
                t0 = t - out.step_time_s
            records.append(StepRecord(plan, t - out.step_time_s - t0))
        q = out.joint_targets_rad - arm_rest
        rows.append((t - t0, out.com_m, out.zmp_m, _foot_row(out.right_foot), _foot_row(out.left_foot),
                     (q[r_sh], q[l_sh])))
    else:
        raise RuntimeError("the engine did not complete the requested steps")

    def col(i):
        return np.array([r[i] for r in rows], dtype=float)

    shift = np.array([origin[0], origin[1], 0.0, 0.0])
    return WalkTrace(command=command, dt_s=dt_s, origin=origin, t_s=col(0), com_m=col(1) - origin,
                     zmp_m=col(2) - origin, right_foot=col(3) - shift, left_foot=col(4) - shift,
                     arm_rad=col(5), steps=records)
