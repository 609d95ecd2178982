"""The settings that several commands take, each declared once: its name (hence its flag,
the same in every command), its help text and its type. A command's settings dataclass
declares such a field with the function of that name and its own default, e.g.
`observation_noise: float = observation_noise(0.1)`; `aliases` are the older flags the
command took for it (accepted for a release, `settings_flags.py` says so in the help).

`tests/python/test_flag_vocabulary.py` holds every command to this vocabulary: a setting
two commands share has one flag, and no flag names two settings."""
from __future__ import annotations

from typing import Any, Sequence

from .registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS, PRE_PRESET_PHYSICS, SCENARIO_HELP
from ..paths import policy_choices_help
from ..robots import DEFAULT_ROBOT, robot_help
from ..settings import setting

_NOISE_HELP = "multiplicative observation noise half-width (0.1 = U[0.9, 1.1])"
_PRESET_HELP = (f"physics preset: {', '.join(PHYSICS_PRESETS)} ({PRE_PRESET_PHYSICS}: the settings before "
                f"presets, {DEFAULT_PHYSICS_PRESET}: the default)")


def _join(base: str, detail: str) -> str:
    return f"{base}; {detail}" if detail else base


def observation_noise(default: float, *, aliases: Sequence[str] = (), name: str | None = None) -> Any:
    return setting(default, help=_NOISE_HELP, aliases=aliases, name=name)


# The engine's opt-in step adjustment (engine::StepAdjustment; docs/design/step_adjustment.md):
# each setting is the env option of its name (batched.STEP_ADJUSTMENT_FIELDS).


def step_adjustment_gain(default: float) -> Any:
    return setting(default, help="the engine's capture-point step adjustment: the swing foot lands this fraction "
                   "of the tilt-estimated capture point's excess over the deadband away from its plan (0: off, "
                   "the paper's engine; docs/design/step_adjustment.md)")


# The step adjustment's bound and deadband when not named, the same for training, evaluate and
# play (the gain's default differs: play's None means the policy's own).
STEP_ADJUSTMENT_MAX_M = 0.08
STEP_ADJUSTMENT_DEADBAND_M = 0.03


def step_adjustment_max_m() -> Any:
    return setting(STEP_ADJUSTMENT_MAX_M, help="largest step adjustment per axis (m)")


def step_adjustment_deadband_m() -> Any:
    return setting(STEP_ADJUSTMENT_DEADBAND_M, help="capture-point deviation (m, per axis) the step adjustment ignores: a gait's "
                   "own sway tilts the torso too")


def seed(default: int, *, of: str, aliases: Sequence[str] = ()) -> Any:
    """of: what the seed decides, e.g. "the episode (terrain, pushes, noise)"."""
    return setting(default, help=f"seed of {of}", kind="seed", aliases=aliases)


def seconds(default: float, *, of: str) -> Any:
    return setting(default, help=f"simulated time (s) {of}")


def robot(default: str = DEFAULT_ROBOT, *, detail: str = "") -> Any:
    """The robot a command runs (robots.py resolves the value: a name or a robot file)."""
    return setting(default, help=_join(robot_help(), detail), metavar="NAME|PATH")


def scenario(default: str, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    return setting(default, help=_join(SCENARIO_HELP, detail), metavar="LETTER", aliases=aliases)


def policy(default: Any, *, detail: str = "") -> Any:
    help_ = _join(policy_choices_help(), detail)
    if isinstance(default, list):
        return setting(help=help_, factory=lambda: list(default))
    return setting(default, help=help_)


def push_force_n(default: Any, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    help_ = _join("push force (N), every 4 s for 25 ms in a random horizontal direction", detail)
    if isinstance(default, list):
        return setting(help=help_, factory=lambda: list(default), metavar="N", aliases=aliases)
    return setting(default, help=help_, metavar="N", aliases=aliases)


def physics_preset(default: Any, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    """default None: the command decides (e.g. the preset a policy was trained under)."""
    help_ = _join(_PRESET_HELP, detail)
    if isinstance(default, list):
        return setting(help=help_, factory=lambda: list(default), choices=PHYSICS_PRESETS, aliases=aliases)
    return setting(default, help=help_, choices=PHYSICS_PRESETS, aliases=aliases)


def num_envs(default: int, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    return setting(default, help=_join("environments stepped together", detail), aliases=aliases)


def num_threads(default: Any, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    return setting(default, help=_join("C++ threads stepping the envs", detail), aliases=aliases)


def total_steps(default: int, *, detail: str = "", aliases: Sequence[str] = ()) -> Any:
    return setting(default, help=_join("environment steps, all envs together", detail), aliases=aliases)


def ray(default: Any, *, of: str) -> Any:
    return setting(default, help=f"run {of} on this Ray cluster: 'auto', 'local' (a one-machine cluster started "
                   "here), HOST:PORT or ray://HOST:10001", metavar="ADDRESS")


def json_output() -> Any:
    return setting(False, help="print the result as JSON (for programs) instead of a summary for people")


def quiet() -> Any:
    return setting(False, help="no progress bar")
