"""A push curriculum: the training push force rises as the policy copes with it.

The level F (N) changes only at checkpoints, where the envs are reset anyway, so a run
resumes exactly: F is saved in the checkpoint, set on the envs before their seeded reset,
and the window it is judged on (the updates since the last checkpoint) restarts there.
Judged by the falls within 2 s of a push's start per push (the env counts both), so
falls the terrain causes without a push (the islands' water, say) do not hold it back.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..files import write_atomic
from .config import TrainConfig

CURRICULUM_CSV = "curriculum.csv"
CURRICULUM_FIELDS = ["update", "steps", "push_force_n", "pushes", "push_falls", "falls_per_push", "next_push_force_n"]
# Fewer pushes than this in a window say too little to move the level.
MIN_PUSHES = 50


@dataclass
class PushCurriculum:
    start_n: float
    max_n: float
    step_n: float
    target: float
    level_n: float

    @staticmethod
    def of(config: TrainConfig) -> "PushCurriculum | None":
        if config.push_curriculum_max_n <= 0:
            return None
        start = config.push_curriculum_start_n
        return PushCurriculum(start, config.push_curriculum_max_n, config.push_curriculum_step_n,
                              config.push_curriculum_target, start)

    def forces(self, config: TrainConfig) -> list[float]:
        """Every pushed env (push force > 0 in the config) at the level; the others at 0."""
        base = config.push_force_n if isinstance(config.push_force_n, list) else [config.push_force_n] * config.num_envs
        return [self.level_n if f > 0 else 0.0 for f in base]

    def judge(self, pushes: int, push_falls: int) -> float:
        """The next level after a window with these counts (and sets it)."""
        if pushes >= MIN_PUSHES:
            rate = push_falls / pushes
            if rate <= self.target:
                self.level_n = min(self.max_n, self.level_n + self.step_n)
            elif rate > 3 * self.target:
                self.level_n = max(self.start_n, self.level_n - self.step_n)
        return self.level_n


def window_counts(env, base: tuple[np.ndarray, np.ndarray]) -> tuple[int, int]:
    """Pushes and push falls in the pushed envs since `base` (env.push_counts() then)."""
    pushes, falls = env.push_counts()
    return int((pushes - base[0]).sum()), int((falls - base[1]).sum())


def truncate_log(run_dir: Path, updates_done: int) -> None:
    """After a resume, drop rows written after the checkpoint (they will be redone)."""
    path = Path(run_dir) / CURRICULUM_CSV
    if not path.exists():
        return
    # Each line keeps its own ending (the csv module's \r\n), so the rows kept are the
    # file's bytes as they were and the rows appended later match them.
    with open(path, newline="") as fh:
        lines = fh.read().splitlines(keepends=True)
    kept = [lines[0]] + [line for line in lines[1:] if int(line.split(",")[0]) <= updates_done]
    write_atomic(path, "".join(kept))
