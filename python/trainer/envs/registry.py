"""What the simulator offers, as Python names it: the scenarios (letter, name, Gymnasium id,
terrain) and the physics presets. Every other module (the Gymnasium registration, the
trainer's config, evaluate, bench, the console command) reads them from here, and this
module reads them from the C++ core (`_core.SCENARIO_REGISTRY`, `_core.PHYSICS_PRESETS`),
where each is declared once.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import _core


@dataclass(frozen=True)
class Scenario:
    letter: str   # the paper's (a)-(d); the C++ core's name
    name: str     # the C++ registry's one-word name: flat, uneven, tilting, islands
    env_id: str   # the Gymnasium id, e.g. cpgwalk/Coman-Flat-v0
    doc: str      # a few words for help texts

    @property
    def terrain(self) -> str:
        return self.name


SCENARIO_TABLE: tuple[Scenario, ...] = tuple(
    Scenario(row["letter"], row["name"], row["gym_id"], row["doc"]) for row in _core.SCENARIO_REGISTRY)
SCENARIO_LETTERS: tuple[str, ...] = tuple(s.letter for s in SCENARIO_TABLE)
# Gymnasium ids, one per scenario of the paper.
ENV_IDS: dict[str, str] = {s.letter: s.env_id for s in SCENARIO_TABLE}
# "a (flat), b (uneven), c (tilting), d (islands)"
SCENARIO_HELP = ", ".join(f"{s.letter} ({s.terrain})" for s in SCENARIO_TABLE)

# Physics presets (solver settings): cpp/sim/physics/src/physics_settings.cpp declares them.
PHYSICS_PRESETS: tuple[str, ...] = tuple(_core.PHYSICS_PRESETS)
DEFAULT_PHYSICS_PRESET: str = _core.DEFAULT_PHYSICS_PRESET
# Runs and results written before physics presets existed ran under these settings.
PRE_PRESET_PHYSICS = "iterations20"


def register_gymnasium_ids() -> None:
    """Registers one Gymnasium id per scenario (`ENV_IDS`), with string entry points into
    `cpgwalk.envs`, as Gymnasium's third-party packages do. Runs on `import cpgwalk`."""
    try:
        import gymnasium
    except ImportError:  # gymnasium is optional for the C++ API
        return
    for letter, env_id in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="cpgwalk.envs:ComanEnv", kwargs={"scenario": letter},
                               vector_entry_point="cpgwalk.envs:ComanVectorEnv")
