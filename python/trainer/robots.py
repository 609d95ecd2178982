"""The robots, as Python names them: a robot value (a robot's name such as 'coman', or the
path of a robot .toml file) resolves to its robot file, and the facts Python needs of it
(its name, its part of the Gymnasium ids, its URDF) are read by the C++ parser
(cpp/sim/model/src/robot_file.cpp), so that one parser checks every robot file."""
from __future__ import annotations

import functools
import importlib
import importlib.metadata
from dataclasses import dataclass
from pathlib import Path

from . import _core
from .paths import robot_names, robots_dir

# The robot of every command, env and config that names none, and of every policy file and
# results file written before robots could be chosen: COMAN.
DEFAULT_ROBOT = "coman"


@dataclass(frozen=True)
class UrdfPackage:
    """An installed package that provides URDFs, as a robot file's [urdf] declares it (the C++
    parser checked each field: cpp/sim/model/src/robot_file_model.cpp)."""
    name: str        # the pip distribution, 'icub-models'
    module: str      # imported to ask the package: <module>.<getter>(model) ...
    getter: str      # ... returns a model's URDF path
    install: str     # the pip command for messages, C++'s (package_install_command, from install_extra)


def _top_level_modules(dist: importlib.metadata.Distribution) -> set[str]:
    """The top-level modules an installed distribution's files provide (from its RECORD; data
    files outside site-packages start with '..')."""
    names = set((dist.read_text("top_level.txt") or "").split())
    for f in dist.files or ():
        first = f.parts[0]
        if len(f.parts) > 1:
            if first != ".." and first != "__pycache__" and not first.endswith((".dist-info", ".egg-info", ".data")):
                names.add(first)
        elif f.suffix in (".py", ".so", ".pyd"):
            names.add(first.split(".")[0])
    return names


def package_urdf(package: UrdfPackage, model: str, robot_name: str) -> str:
    """The URDF of `model` in the installed `package`, through the package's own API;
    ValueError naming the robot, the package and the pip command when it is missing or
    lacks the model. Importing the module runs its code, so only a module that the declared
    distribution itself installs is imported: a robot file cannot make us import another."""
    install = package.install
    missing = (f"robot '{robot_name}' needs the {package.name} package for its URDF {model}, and it is not "
               f"installed: {install}")
    try:
        dist = importlib.metadata.distribution(package.name)
    except importlib.metadata.PackageNotFoundError as e:
        raise ValueError(missing) from e
    top = package.module.split(".")[0]
    provided = _top_level_modules(dist)
    if top not in provided:
        raise ValueError(f"robot '{robot_name}': [urdf] python_module {package.module!r} is not a module of the "
                         f"installed {package.name} (it provides: {', '.join(sorted(provided)) or 'none'}); "
                         "only the declared package's own module is imported")
    try:
        module = importlib.import_module(package.module)
    except ImportError as e:
        raise ValueError(missing) from e
    getter = getattr(module, package.getter, None)
    if not callable(getter):
        raise ValueError(f"robot '{robot_name}': [urdf] python_getter {package.getter!r} is no function of "
                         f"{package.module} (the installed {package.name})")
    try:
        path = Path(getter(model))
    except FileNotFoundError as e:
        raise ValueError(f"robot '{robot_name}': the installed {package.name} has no model {model!r} ({e})") from e
    if not path.is_file():
        raise ValueError(f"robot '{robot_name}': {package.name} names {path} for model {model!r}, which is no file; "
                         f"reinstall it: {install}")
    return str(path)


@dataclass(frozen=True)
class Robot:
    file: str        # the robot file, as the lookup found it
    name: str        # the file's `name`: what policy files and configs compare
    gym_name: str    # cpgwalk/<gym_name>-Flat-v0
    urdf_file: str | None   # the URDF the file names by path, resolved against its folder
    urdf_package: UrdfPackage | None  # or the package (None for a path) ...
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
    package = None
    if info["urdf_package"]:
        package = UrdfPackage(info["urdf_package"], info["urdf_python_module"], info["urdf_python_getter"],
                              info["urdf_install_command"])
    return Robot(info["file"], info["name"], info["gym_name"], info["urdf_path"], package, info["urdf_model"],
                 int(info["num_joints"]))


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
