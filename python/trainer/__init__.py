"""cpgwalk: a CPG-ZMP walk engine, a Bullet simulation of the COMAN humanoid, and residual
reinforcement learning with symmetry losses.

The walk engine and the simulator are C++ (`cpgwalk._core`); this package re-exports them
and adds the default model path (`World`). The sub-packages, by job: `envs` (the learning
environments, Gymnasium envs, the scenario registry), `rl` (PPO, MSL/PSL, the trainer),
`evaluation` (Table I), `viz` (figures, plots, replays), `bench` (measurements) and `cli`
(the `cpgwalk` command). docs/architecture_python.md draws how they depend on each other.
"""
from __future__ import annotations

from . import _core
from ._core import (  # noqa: F401  (re-exported)
    DEFAULT_SOLVER_ITERATIONS,
    DEFAULT_TIME_STEP_S,
    JOINT_NAMES,
    NOMINAL_POSE_RAD,
    PHYSICS_PRESETS,
    SCENARIOS,
    ModelError,
)
from ._core import (  # noqa: F401  (re-exported: the walk engine)
    LEG_GEOMETRY,
    LEG_JOINT_ORDER,
    PARAMETER_NAMES,
    PARAMETERS,
    CommandLimits,
    EngineConfig,
    EngineOutput,
    Foot,
    IkResult,
    PfsOscillator,
    Pose2,
    StepPlan,
    WalkCommand,
    WalkController,
    WalkEngine,
    WalkParameters,
    WalkState,
    command_from_velocity,
    command_limit_violation,
    leg_fk,
    leg_ik,
    upper_body_pose,
    velocity_limits,
)

__all__ = ["World", "ModelError", "JOINT_NAMES", "SCENARIOS", "ENV_IDS", "NOMINAL_POSE_RAD",
           "DEFAULT_TIME_STEP_S", "DEFAULT_SOLVER_ITERATIONS", "PHYSICS_PRESETS", "assets_dir", "coman_urdf",
           "PARAMETERS", "PARAMETER_NAMES", "WalkParameters", "WalkCommand", "CommandLimits",
           "WalkState", "Foot", "Pose2", "PfsOscillator", "StepPlan", "EngineConfig", "EngineOutput",
           "WalkEngine", "WalkController", "IkResult", "leg_ik", "leg_fk", "LEG_JOINT_ORDER",
           "LEG_GEOMETRY", "command_from_velocity", "velocity_limits", "command_limit_violation",
           "upper_body_pose"]


from .paths import assets_dir, coman_urdf  # noqa: E402,F401  (re-exported)
from .envs.registry import ENV_IDS, register_gymnasium_ids  # noqa: E402,F401  (ENV_IDS re-exported)

# Registered on `import cpgwalk`, as Gymnasium's third-party packages do.
register_gymnasium_ids()


class World(_core.World):
    """A COMAN world in scenario ``"a"``..``"d"`` (see ``cpgwalk.SCENARIOS``).

    ``model_path`` defaults to the shipped COMAN URDF; every other keyword is the
    C++ core's (``time_step_s``, ``solver_iterations``, ``observation_noise``, ...).
    """

    OPTIONS = ("physics_preset", "time_step_s", "solver_iterations", "observation_noise", "coman", "fixed_base",
               "base_position", "gravity_mps2")

    def __init__(self, scenario: str = "a", seed: int = 0, *, model_path: str | None = None,
                 **kwargs):
        unknown = sorted(set(kwargs) - set(self.OPTIONS))
        if unknown:
            raise TypeError(f"World: unknown keyword(s) {', '.join(unknown)}; accepted: model_path, "
                            f"{', '.join(self.OPTIONS)}")
        seed = _core.check_seed(seed)
        super().__init__(scenario, seed, model_path=model_path or coman_urdf(), **kwargs)
