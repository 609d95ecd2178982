"""cpgwalk: a CPG-ZMP walk engine, a Bullet simulation of the COMAN humanoid, and (in
later modules) residual reinforcement learning with symmetry losses.

The simulator core is C++ (`cpgwalk._core`); this package adds the default model path
and the command-line tool.
"""
from __future__ import annotations

from pathlib import Path

from . import _core
from ._core import (  # noqa: F401  (re-exported)
    DEFAULT_SOLVER_ITERATIONS,
    DEFAULT_TIME_STEP_S,
    JOINT_NAMES,
    NOMINAL_POSE_RAD,
    SCENARIOS,
    ModelError,
)

__all__ = ["World", "ModelError", "JOINT_NAMES", "SCENARIOS", "NOMINAL_POSE_RAD",
           "DEFAULT_TIME_STEP_S", "DEFAULT_SOLVER_ITERATIONS", "assets_dir", "coman_urdf"]


def assets_dir() -> Path:
    """Folder of the installed models (``assets/`` in the source tree)."""
    return Path(__file__).resolve().parent / "assets"


def coman_urdf() -> str:
    """Path of the COMAN model shipped with the package."""
    return str(assets_dir() / "coman" / "coman.urdf")


class World(_core.World):
    """A COMAN world in scenario ``"a"``..``"d"`` (see ``cpgwalk.SCENARIOS``).

    ``model_path`` defaults to the shipped COMAN URDF; every other keyword is the
    C++ core's (``time_step_s``, ``solver_iterations``, ``observation_noise``, ...).
    """

    def __init__(self, scenario: str = "a", seed: int = 0, *, model_path: str | None = None,
                 **kwargs):
        super().__init__(scenario, seed, model_path=model_path or coman_urdf(), **kwargs)
