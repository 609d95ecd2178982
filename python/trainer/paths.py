"""Where the package's files are: the COMAN model (assets/, installed beside the compiled
module `_core`), the robot files (robots/, beside it too) and the shipped policies
(policies/, beside this file)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from . import _core

PACKAGE_DIR = Path(__file__).resolve().parent
POLICIES_DIR = PACKAGE_DIR / "policies"


@dataclass(frozen=True)
class ShippedPolicy:
    """A trained policy the package ships: its torch file (weights, normalizer, config)
    beside its plain-text export for the C++ binary (the same stem, .txt)."""
    file: str
    label: str       # its rows in tables
    trained_on: str  # what it met in training, for help texts and the README

    @property
    def path(self) -> Path:
        return POLICIES_DIR / self.file


# The policies the commands take by name (--policy NAME); 'baseline' is the walk engine
# alone. One entry per shipped policy: a new one is a line here and its two files.
BASELINE = "baseline"
SHIPPED_POLICIES = {
    "shipped": ShippedPolicy("coman_b_ppo_psl.pt", "Ours (shipped)",
                             "(b) only, no pushes or noise: the paper's protocol"),
    "robust": ShippedPolicy("coman_robust_ppo_psl.pt", "Ours (robust)",
                            "(a)-(d) mixed, pushes up to 400 N every 3-5 s, 10 % noise: beyond the paper"),
}
POLICY_NAMES = (BASELINE, *SHIPPED_POLICIES)
# The policy of the README's figures and of the commands' defaults.
SHIPPED_POLICY = SHIPPED_POLICIES["shipped"].path


def named_policy_file(name: str) -> Optional[Path]:
    """The file of a --policy value: a shipped policy's by its name, None for the
    baseline, else the value as a path."""
    if name == BASELINE:
        return None
    return SHIPPED_POLICIES[name].path if name in SHIPPED_POLICIES else Path(name)


def policy_choices_help() -> str:
    """The accepted --policy values, for help texts."""
    shipped = "; ".join(f"'{n}' (trained on {p.trained_on})" for n, p in SHIPPED_POLICIES.items())
    return f"'{BASELINE}' (the walk engine alone), {shipped}, or a policy .pt file"


def assets_dir() -> Path:
    """Folder of the installed models (``assets/`` in the source tree). CMake installs it
    beside the compiled module, which in an editable install is not beside this file."""
    return Path(_core.__file__).resolve().parent / "assets"


def coman_urdf() -> str:
    """Path of the COMAN model shipped with the package."""
    return str(assets_dir() / "coman" / "coman.urdf")


def robots_dir() -> Path:
    """Folder of the installed robot files (``robots/`` in the source tree), beside the
    assets their URDF paths point into."""
    return Path(_core.__file__).resolve().parent / "robots"


def robot_file(name: str) -> Path:
    """The robot file of a robot name ('coman'). ValueError naming the robot and the
    known ones if there is none (the lookup is the C++ one, sim::find_robot_file)."""
    return Path(_core.find_robot_file(name, [str(robots_dir())]))


def robot_names() -> list[str]:
    """The robots the package has a file for."""
    return list(_core.known_robots([str(robots_dir())]))
