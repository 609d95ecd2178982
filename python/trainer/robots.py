"""The robots, as Python names them: a robot value (a robot's name such as 'coman', or the
path of a robot .toml file) resolves to its robot file, and the facts Python needs of it
(its name, its part of the Gymnasium ids, its URDF) are read by the C++ parser
(cpp/sim/model/src/robot_file.cpp), so that one parser checks every robot file."""
from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from pathlib import Path

from . import _core
from .paths import robot_names, robots_dir

# The robot of every command, env and config that names none, and of every policy file and
# results file written before robots could be chosen: COMAN.
DEFAULT_ROBOT = "coman"


# The packages a robot file's [urdf] may take its URDF from: the module to import, the call
# that returns a model's URDF path, and the extra of cpgwalk that installs the package
# (pyproject.toml). C++ knows the same packages (cpp/sim/model/src/package_urdf.cpp).
URDF_PACKAGES = {"icub-models": ("icub_models", "get_model_file", "icub")}


def package_urdf(package: str, model: str, robot_name: str) -> str:
    """The URDF of `model` in the installed `package`, through the package's own API;
    ValueError naming the robot, the package and the pip command when it is missing or
    lacks the model."""
    if package not in URDF_PACKAGES:
        raise ValueError(f"robot '{robot_name}': unknown URDF package {package!r} (known: {', '.join(URDF_PACKAGES)})")
    module_name, getter, extra = URDF_PACKAGES[package]
    install = f"pip install 'cpgwalk[{extra}]' (or pip install {package})"
    try:
        module = importlib.import_module(module_name)
    except ImportError as e:
        raise ValueError(f"robot '{robot_name}' needs the {package} package for its URDF {model}, and it is not "
                         f"installed: {install}") from e
    try:
        path = Path(getattr(module, getter)(model))
    except FileNotFoundError as e:
        raise ValueError(f"robot '{robot_name}': the installed {package} has no model {model!r} ({e})") from e
    if not path.is_file():
        raise ValueError(f"robot '{robot_name}': {package} names {path} for model {model!r}, which is no file; "
                         f"reinstall it: {install}")
    return str(path)


@dataclass(frozen=True)
class Robot:
    file: str        # the robot file, as the lookup found it
    name: str        # the file's `name`: what policy files and configs compare
    gym_name: str    # cpgwalk/<gym_name>-Flat-v0
    urdf_file: str | None   # the URDF the file names by path, resolved against its folder
    urdf_package: str       # or the package ('' for a path) ...
    urdf_model: str         # ... and its model the URDF comes from
    num_joints: int

    @property
    def urdf_path(self) -> str:
        """The URDF: the file's path, or the installed package's model (ValueError naming the
        package and the pip command if it is missing). Resolved when asked, so that listing
        or naming a robot needs no package."""
        if self.urdf_file is not None:
            return self.urdf_file
        return package_urdf(self.urdf_package, self.urdf_model, self.name)


def robot_file_of(value: str) -> Path:
    """The robot file of a robot value: a path as it is, a name found among the package's
    robot files. ValueError naming the value (and for a name the known robots) otherwise."""
    if not isinstance(value, str) or not value:
        raise ValueError(f"robot {value!r}: expected a robot name ({', '.join(robot_names())}) or a robot "
                         ".toml file's path")
    return Path(_core.resolve_robot_file(value, [str(robots_dir())]))


@functools.lru_cache(maxsize=None)
def robot(value: str) -> Robot:
    """The robot a value names, its file read and checked (RobotFileError, a ValueError,
    naming the file, line and field if it does not validate)."""
    info = _core.robot_info(str(robot_file_of(value)))
    return Robot(info["file"], info["name"], info["gym_name"], info["urdf_path"], info["urdf_package"],
                 info["urdf_model"], int(info["num_joints"]))


def robot_help() -> str:
    """The accepted robot values, for help texts."""
    return f"the robot: {', '.join(robot_names())} (default {DEFAULT_ROBOT}) or a robot .toml file's path"


def check_same_robot(trained_on: str, asked: str, what: str) -> None:
    """ValueError naming both robots if a policy trained on `trained_on` (a robot name) is
    asked to run on the robot value `asked`: its observations and actions are another
    body's. `what` names the policy."""
    name = robot(asked).name
    if name != trained_on:
        raise ValueError(f"{what} was trained on robot '{trained_on}', not on robot '{name}' (--robot {asked}); "
                         f"give --robot {trained_on} or a policy trained on '{name}'")
