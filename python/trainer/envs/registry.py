"""What the simulator offers, as Python names it: the scenarios (letter, name, Gymnasium id,
terrain) and the physics presets. Every other module (the Gymnasium registration, the
trainer's config, evaluate, bench, the console command) reads them from here, and this
module reads them from the C++ core (`_core.SCENARIO_REGISTRY`, `_core.PHYSICS_PRESETS`),
where each is declared once.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import _core
from ..paths import robot_names
from ..robots import DEFAULT_ROBOT, robot


@dataclass(frozen=True)
class Scenario:
    letter: str    # the paper's (a)-(d); the C++ core's name
    name: str      # the C++ registry's one-word name: flat, uneven, tilting, islands
    gym_name: str  # its part of the Gymnasium ids: Flat in cpgwalk/Coman-Flat-v0
    doc: str       # a few words for help texts

    @property
    def terrain(self) -> str:
        return self.name

    def env_id(self, robot_gym_name: str) -> str:
        """The Gymnasium id of this scenario for a robot (its robot file's gym_name)."""
        return f"cpgwalk/{robot_gym_name}-{self.gym_name}-v0"


SCENARIO_TABLE: tuple[Scenario, ...] = tuple(
    Scenario(row["letter"], row["name"], row["gym_name"], row["doc"]) for row in _core.SCENARIO_REGISTRY)
SCENARIO_LETTERS: tuple[str, ...] = tuple(s.letter for s in SCENARIO_TABLE)


def env_ids(robot_value: str) -> dict[str, str]:
    """The Gymnasium ids of a robot (a name or a robot file), one per scenario of the paper."""
    gym_name = robot(robot_value).gym_name
    return {s.letter: s.env_id(gym_name) for s in SCENARIO_TABLE}


# COMAN's Gymnasium ids (cpgwalk/Coman-Flat-v0, ...), as before robots could be chosen.
ENV_IDS: dict[str, str] = env_ids(DEFAULT_ROBOT)
# "a (flat), b (uneven), c (tilting), d (islands)"
SCENARIO_HELP = ", ".join(f"{s.letter} ({s.terrain})" for s in SCENARIO_TABLE)

# Physics presets (solver settings): cpp/sim/physics/src/physics_settings.cpp declares them.
PHYSICS_PRESETS: tuple[str, ...] = tuple(_core.PHYSICS_PRESETS)
DEFAULT_PHYSICS_PRESET: str = _core.DEFAULT_PHYSICS_PRESET
# Runs and results written before physics presets existed ran under these settings.
PRE_PRESET_PHYSICS = "iterations20"


def register_gymnasium_ids(robots=None) -> None:
    """Registers one Gymnasium id per scenario for each robot (`env_ids`; by default every
    robot the package has a file for), with string entry points into `cpgwalk.envs`, as
    Gymnasium's third-party packages do. Runs on `import cpgwalk`."""
    try:
        import gymnasium
    except ImportError:  # gymnasium is optional for the C++ API
        return
    for name in robot_names() if robots is None else robots:
        for letter, env_id in env_ids(name).items():
            if env_id not in gymnasium.registry:
                gymnasium.register(id=env_id, entry_point="cpgwalk.envs:ComanEnv",
                                   kwargs={"scenario": letter, "robot": name},
                                   vector_entry_point="cpgwalk.envs:ComanVectorEnv")
