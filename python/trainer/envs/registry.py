"""What the simulator offers, as Python names it: the scenarios (letter, name, Gymnasium id,
terrain) and the physics presets. Every other module (the Gymnasium registration, the
trainer's config, evaluate, bench, the console command) reads them from here.

The letters and the preset names are the C++ core's (`_core.SCENARIOS`,
`_core.PHYSICS_PRESETS`); the Gymnasium names are Python's. A test checks that this table
covers `_core.SCENARIOS` exactly. When the C++ side exports its own scenario registry,
only this module changes.
"""
from __future__ import annotations

from dataclasses import dataclass

from .. import _core


@dataclass(frozen=True)
class Scenario:
    letter: str   # the paper's (a)-(d); the C++ core's name
    name: str     # in the Gymnasium id
    terrain: str  # a few words for help texts

    @property
    def env_id(self) -> str:
        return f"cpgwalk/Coman-{self.name}-v0"


SCENARIO_TABLE: tuple[Scenario, ...] = (
    Scenario("a", "Flat", "flat"),
    Scenario("b", "Uneven", "uneven"),
    Scenario("c", "Tilting", "tilting"),
    Scenario("d", "Islands", "islands"),
)
SCENARIO_LETTERS: tuple[str, ...] = tuple(s.letter for s in SCENARIO_TABLE)
# Gymnasium ids, one per scenario of the paper.
ENV_IDS: dict[str, str] = {s.letter: s.env_id for s in SCENARIO_TABLE}
# "a (flat), b (uneven), c (tilting), d (islands)"
SCENARIO_HELP = ", ".join(f"{s.letter} ({s.terrain})" for s in SCENARIO_TABLE)

# Physics presets (solver settings): cpp/sim/src/physics_settings.cpp declares them.
PHYSICS_PRESETS: tuple[str, ...] = tuple(_core.PHYSICS_PRESETS)
DEFAULT_PHYSICS_PRESET = "default"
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
