"""Where the package's files are: the COMAN model (assets/, installed beside the compiled
module `_core`) and the shipped policies (policies/, beside this file)."""
from __future__ import annotations

from pathlib import Path

from . import _core

PACKAGE_DIR = Path(__file__).resolve().parent
# The trained PPO+PSL policy of the README (weights, normalizer, config) and its plain-text
# export for the C++ binary.
SHIPPED_POLICY = PACKAGE_DIR / "policies" / "coman_b_ppo_psl.pt"


def assets_dir() -> Path:
    """Folder of the installed models (``assets/`` in the source tree). CMake installs it
    beside the compiled module, which in an editable install is not beside this file."""
    return Path(_core.__file__).resolve().parent / "assets"


def coman_urdf() -> str:
    """Path of the COMAN model shipped with the package."""
    return str(assets_dir() / "coman" / "coman.urdf")
