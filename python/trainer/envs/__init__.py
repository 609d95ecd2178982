"""The learning environments: the training API (`BatchedEnv`, `StepResult`, the baseline
policy, the layout constants), the Gymnasium envs (`ComanEnv`, `ComanVectorEnv`, registered
as `ENV_IDS`), and the registry of scenarios and physics presets (`registry`)."""
from __future__ import annotations

from .batched import (
    ACTION_BLOCKS,
    ACTION_SIZE,
    ENV_OPTIONS,
    FALL_REASONS,
    MAX_ENVS,
    MAX_STEP_ADJUSTMENT_GAIN,
    MAX_STEP_ADJUSTMENT_M,
    MAX_THREADS,
    OBSERVATION_BLOCKS,
    OBSERVATION_SIZE,
    SYMMETRIES,
    RolloutPolicy,
    BaselinePolicy,
    BatchedEnv,
    StepResult,
    check_options,
)
from .registry import ENV_IDS, PHYSICS_PRESETS, SCENARIO_LETTERS, SCENARIO_TABLE

__all__ = ["ACTION_BLOCKS", "ACTION_SIZE", "ENV_OPTIONS", "FALL_REASONS", "MAX_ENVS", "MAX_THREADS",
           "MAX_STEP_ADJUSTMENT_GAIN", "MAX_STEP_ADJUSTMENT_M",
           "OBSERVATION_BLOCKS", "OBSERVATION_SIZE", "SYMMETRIES", "RolloutPolicy", "BaselinePolicy", "BatchedEnv",
           "StepResult",
           "check_options", "ENV_IDS", "PHYSICS_PRESETS", "SCENARIO_LETTERS", "SCENARIO_TABLE"]

try:
    from .gymnasium_envs import ComanEnv, ComanVectorEnv
    __all__ += ["ComanEnv", "ComanVectorEnv"]
except ImportError:  # gymnasium is optional for the C++ API
    pass
