"""The robots, as Python names them: a robot value (a robot's name such as 'coman', or the
path of a robot .toml file) resolves to its robot file, and the facts Python needs of it
(its name, its part of the Gymnasium ids, its URDF) are read by the C++ parser
(cpp/sim/model/src/robot_file.cpp), so that one parser checks every robot file."""
from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

from . import _core
from .paths import robot_names, robots_dir

# The robot of every command, env and config that names none, and of every policy file and
# results file written before robots could be chosen: COMAN.
DEFAULT_ROBOT = "coman"


@dataclass(frozen=True)
class Robot:
    file: str        # the robot file, as the lookup found it
    name: str        # the file's `name`: what policy files and configs compare
    gym_name: str    # cpgwalk/<gym_name>-Flat-v0
    urdf_path: str   # the URDF the file names, resolved against its folder
    num_joints: int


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
    return Robot(info["file"], info["name"], info["gym_name"], info["urdf_path"], int(info["num_joints"]))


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
