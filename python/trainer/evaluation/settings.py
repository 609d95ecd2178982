"""What an evaluation runs: the policies (`PolicySpec`), the settings that decide its
results (`EvalSettings`), and the chunks its episodes run in (each chunk's episode indices
and its seed)."""
from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from ..envs import MAX_ENVS, MAX_STEP_ADJUSTMENT_GAIN, MAX_STEP_ADJUSTMENT_M
from ..envs.registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS, PRE_PRESET_PHYSICS, SCENARIO_HELP, SCENARIO_LETTERS
from ..paths import POLICY_NAMES
from ..settings import setting
from ..envs.batched import STEP_ADJUSTMENT_FIELDS
from ..envs.shared_settings import (observation_noise, robot as robot_setting,
                                   step_adjustment_deadband_m, step_adjustment_gain, step_adjustment_max_m)
from ..robots import DEFAULT_ROBOT, robot


# Bounds that keep an evaluation finite (the paper: 1000 episodes, a 1000 s cap).
MAX_EPISODES = 100_000
MAX_CAP_S = 100_000.0


@dataclass
class EvalSettings:
    """Everything that decides the results (threads do not: the envs are deterministic
    whatever thread steps them). Each field is one flag of `cpgwalk evaluate`."""
    # scenarios, forces and noise keep their names in results files (`key`, the header); on
    # the command line they are the settings every command names so (envs/shared_settings.py).
    scenarios: list[str] = setting(help=SCENARIO_HELP + "; several: a table row each", metavar="LETTER",
                                   factory=lambda: list(SCENARIO_LETTERS), name="scenario", aliases=["--scenarios"])
    forces: list[float] = setting(help="push forces (N), every push_interval_s for push_duration_s in a random "
                                  "horizontal direction; several: a table column each",
                                  factory=lambda: [0.0, 300.0, 400.0], metavar="N", name="push_force_n",
                                  aliases=["--forces"])
    noise: float = observation_noise(0.1, aliases=["--noise"], name="observation_noise")
    robot: str = robot_setting(detail="every policy must have been trained on it")
    episodes: int = setting(20, help="episodes per configuration (the paper: 1000)")
    episodes_short: int = setting(0, help="the paper-protocol top-up: a configuration whose mean duration over its "
                                  "first --episodes is under --short-s runs this many episodes in all (0: off)")
    short_s: float = setting(100.0, help="mean duration (s) under which --episodes-short applies")
    cap_s: float = setting(1000.0, help="episode time cap (s)", aliases=["--cap"])
    seed: int = setting(0, help="evaluation seed (the chunks' seeds derive from it)", kind="seed")
    num_envs: int = setting(8, help="parallel envs per configuration")
    chunk_episodes: int = setting(0, help="episodes per chunk, the unit of resume; 0: 2 x num-envs")
    push_interval_s: float = setting(4.0, help="time between pushes (s)")
    push_duration_s: float = setting(0.025, help="duration of a push (s)")
    physics_preset: str = setting(DEFAULT_PHYSICS_PRESET, aliases=["--physics"],
                                  help=f"physics preset: {', '.join(PHYSICS_PRESETS)} ({PRE_PRESET_PHYSICS}: the "
                                  "settings before presets); not given, `cpgwalk evaluate` takes the one the "
                                  "policies were trained under (`policies_physics`), this default for the "
                                  "baseline alone")
    # Not given, `cpgwalk evaluate` takes the policies' training setting (`policies_step_adjustment`).
    step_adjustment_gain: float = step_adjustment_gain(0.0)
    step_adjustment_max_m: float = step_adjustment_max_m()
    step_adjustment_deadband_m: float = step_adjustment_deadband_m()

    def validate(self) -> "EvalSettings":
        try:
            robot(self.robot)
        except ValueError as e:  # it names the value (and the known robots)
            raise ValueError(f"--robot: {e}") from None
        if not self.scenarios:
            raise ValueError("--scenario: give at least one scenario")
        if self.physics_preset not in PHYSICS_PRESETS:
            raise ValueError(f"--physics-preset must be one of {', '.join(PHYSICS_PRESETS)}, got '{self.physics_preset}'")
        for s in self.scenarios:
            if s not in SCENARIO_LETTERS:
                raise ValueError(f"unknown scenario '{s}' (choose from {', '.join(SCENARIO_LETTERS)})")
        if not self.forces:
            raise ValueError("--push-force-n: give at least one force")
        for f in self.forces:
            if not (math.isfinite(f) and f >= 0):
                raise ValueError(f"--push-force-n: a push force must be finite and >= 0 N, got {f}")
        if not (math.isfinite(self.noise) and 0 <= self.noise < 1):
            raise ValueError(f"--observation-noise must be in [0, 1) (0.1 = +-10 %), got {self.noise}")
        if isinstance(self.episodes, bool) or not isinstance(self.episodes, int) or not 1 <= self.episodes <= MAX_EPISODES:
            raise ValueError(f"--episodes must be an integer in [1, {MAX_EPISODES}], got {self.episodes}")
        if not isinstance(self.episodes_short, int) or not (self.episodes_short == 0
                                                            or self.episodes <= self.episodes_short <= MAX_EPISODES):
            raise ValueError(f"--episodes-short must be 0 (off) or an integer >= --episodes ({self.episodes}) "
                             f"and <= {MAX_EPISODES}, got {self.episodes_short}")
        if not (math.isfinite(self.short_s) and self.short_s > 0):
            raise ValueError(f"--short-s must be a positive number of seconds, got {self.short_s}")
        if not (math.isfinite(self.cap_s) and 0 < self.cap_s <= MAX_CAP_S):
            raise ValueError(f"--cap-s must be in (0, {MAX_CAP_S:g}] seconds, got {self.cap_s}")
        if not (math.isfinite(self.push_interval_s) and 0 < self.push_interval_s <= MAX_CAP_S):
            raise ValueError(f"--push-interval-s must be in (0, {MAX_CAP_S:g}] seconds, got {self.push_interval_s}")
        if not (math.isfinite(self.push_duration_s) and 0 < self.push_duration_s <= self.push_interval_s):
            raise ValueError(f"--push-duration-s must be in (0, --push-interval-s ({self.push_interval_s:g})] "
                             f"seconds, got {self.push_duration_s}")
        if not (math.isfinite(self.step_adjustment_gain) and 0 <= self.step_adjustment_gain <= MAX_STEP_ADJUSTMENT_GAIN):
            raise ValueError(f"--step-adjustment-gain must be in [0, {MAX_STEP_ADJUSTMENT_GAIN:g}] (0: off), "
                             f"got {self.step_adjustment_gain}")
        if not (math.isfinite(self.step_adjustment_max_m) and 0 < self.step_adjustment_max_m <= MAX_STEP_ADJUSTMENT_M):
            raise ValueError(f"--step-adjustment-max-m must be in (0, {MAX_STEP_ADJUSTMENT_M:g}] m, "
                             f"got {self.step_adjustment_max_m}")
        if not (math.isfinite(self.step_adjustment_deadband_m) and 0 <= self.step_adjustment_deadband_m
                <= MAX_STEP_ADJUSTMENT_M):
            raise ValueError(f"--step-adjustment-deadband-m must be in [0, {MAX_STEP_ADJUSTMENT_M:g}] m, "
                             f"got {self.step_adjustment_deadband_m}")
        if not 1 <= self.num_envs <= MAX_ENVS:
            raise ValueError(f"--num-envs must be in [1, {MAX_ENVS}], got {self.num_envs}")
        if self.chunk_episodes == 0:
            self.chunk_episodes = 2 * self.num_envs
        if not 1 <= self.chunk_episodes <= MAX_EPISODES:
            raise ValueError(f"--chunk-episodes must be in [1, {MAX_EPISODES}], got {self.chunk_episodes}")
        if self.seed < 0:
            raise ValueError(f"--seed must be >= 0, got {self.seed}")
        # Order kept, duplicates dropped.
        self.scenarios = list(dict.fromkeys(self.scenarios))
        self.forces = list(dict.fromkeys(float(f) for f in self.forces))
        return self

    @property
    def envs_per_chunk(self) -> int:
        """Envs stepped together: no more than a chunk's (or the whole evaluation's) episodes."""
        return min(self.num_envs, self.chunk_episodes, self.episodes)

    def needs_top_up(self, episodes: list[dict]) -> bool:
        """Whether a configuration with these first `episodes` runs on to `episodes_short`."""
        return (self.episodes_short > self.episodes
                and sum(e["duration_s"] for e in episodes) / len(episodes) < self.short_s)

    @property
    def first_chunks(self) -> int:
        """How many chunks the first --episodes take; the top-up's chunks follow them."""
        return len(chunk_ranges(self.episodes, self.chunk_episodes))

    def top_up_ranges(self) -> list[tuple[int, int]]:
        """The top-up's chunks (episode index ranges): they continue the first chunks, whose
        indices, seeds and episodes stay those of a run without top-up."""
        return [(a, min(a + self.chunk_episodes, self.episodes_short))
                for a in range(self.episodes, self.episodes_short, self.chunk_episodes)]

    def key(self) -> dict:
        """The settings a results file must share to be resumed. The top-up's are not among
        them: it only adds chunks after the first ones, so a file of the plain protocol is
        resumed, and topped up, by the paper's (a file topped up to one --episodes-short
        and read with another is refused at the chunk whose size differs)."""
        d = asdict(self)
        del d["scenarios"], d["forces"], d["episodes_short"], d["short_s"]  # any configurations, any top-up
        if d["robot"] == DEFAULT_ROBOT:
            # A results file written before robots could be chosen is COMAN's: its key has no
            # robot, and COMAN's keeps that key so that such a file is still resumed.
            del d["robot"]
        if d["step_adjustment_gain"] == 0:
            # Off, as every results file written before the adjustment existed: the same key.
            for k in STEP_ADJUSTMENT_FIELDS:
                del d[k]
        return d


def force_label(f: float):
    return int(f) if float(f).is_integer() else float(f)


def chunk_seed(seed: int, scenario: str, force_n: float, chunk: int) -> int:
    text = f"cpgwalk-eval|{seed}|{scenario}|{float(force_n)!r}|{chunk}".encode()
    return int.from_bytes(hashlib.blake2b(text, digest_size=8).digest(), "little") >> 2


def chunk_ranges(episodes: int, chunk_episodes: int) -> list[tuple[int, int]]:
    return [(s, min(s + chunk_episodes, episodes)) for s in range(0, episodes, chunk_episodes)]


@dataclass
class PolicySpec:
    name: str            # as given: 'baseline', a shipped policy's name or a path
    policy: Callable[[np.ndarray], np.ndarray]
    source: str          # the file it came from, or 'baseline'
    digest: str          # sha256 of the file ('baseline' for the baseline)
    trained_physics: Optional[str] = None  # the preset its training ended under; None: the baseline
    # Its training's step adjustment (gain, max_m, deadband_m); None: the baseline.
    trained_step_adjustment: Optional[tuple[float, float, float]] = None

    @property
    def is_baseline(self) -> bool:
        return self.name == "baseline"


def _trained_alike(policies: Sequence[PolicySpec], attr: str, refusal: str, show: Callable[[object], str]):
    """The one value of `attr` the trained policies share (None for the baseline alone);
    ValueError `refusal`, each policy's value shown, when they differ: the rows of one
    table share their engine and physics."""
    trained = {p.name: getattr(p, attr) for p in policies if getattr(p, attr) is not None}
    values = set(trained.values())
    if len(values) > 1:
        raise ValueError(refusal.format(", ".join(f"{n}: {show(t)}" for n, t in trained.items())))
    return values.pop() if values else None


def policies_physics(policies: Sequence[PolicySpec]) -> str:
    """The physics preset an evaluation runs under when none is given: the one the trained
    policies were trained under at the end of their training (a policy meets the solver it
    learned on), the default preset for the baseline alone."""
    preset = _trained_alike(policies, "trained_physics", "--physics-preset: the policies were trained under "
                            "different physics presets ({}); name the one to evaluate under (one of "
                            + ", ".join(PHYSICS_PRESETS) + ")", str)
    return preset or DEFAULT_PHYSICS_PRESET


def policies_step_adjustment(policies: Sequence[PolicySpec]) -> Optional[tuple[float, float, float]]:
    """The engine's step adjustment (gain, max_m, deadband_m) when none is given: the trained
    policies' (a policy meets the engine it learned on); None for the baseline alone (the
    flags' defaults: off)."""
    return _trained_alike(policies, "trained_step_adjustment", "--step-adjustment-gain: the policies were trained "
                          "with different step adjustments ({}); name the one to evaluate with",
                          lambda t: f"gain {t[0]:g}, max {t[1]:g} m, deadband {t[2]:g} m")


def take_policies_defaults(settings: EvalSettings, policies: Sequence[PolicySpec], given) -> list[str]:
    """What the policies decide unless the command line did: the physics preset and the
    step adjustment they were trained under. Returns what was taken, for the user."""
    taken = []
    if "physics_preset" not in given:
        settings.physics_preset = policies_physics(policies)
        taken.append(f"physics {settings.physics_preset} (the policies' training physics; --physics names another)")
    if not set(given) & set(STEP_ADJUSTMENT_FIELDS):
        trained = policies_step_adjustment(policies)
        if trained is not None and trained[0] > 0:
            settings.step_adjustment_gain, settings.step_adjustment_max_m, settings.step_adjustment_deadband_m = trained
            taken.append(f"step adjustment gain {trained[0]:g}, max {trained[1]:g} m, deadband {trained[2]:g} m (the "
                         "policies' training; --step-adjustment-gain 0 turns it off)")
    return taken


def short_names(policies: Sequence[str]) -> dict[str, str]:
    """Each policy's shortest trailing part of its path that tells it from the other
    policy files (the named ones, "baseline" and the shipped policies, stay as they are):
    runs/a/policy.pt and runs/b/policy.pt become a/policy.pt and b/policy.pt. Table rows and
    replay file names both use it, so two files of the same name never share a row or a file."""
    files = [p for p in policies if p not in POLICY_NAMES]
    parts = {p: Path(p).parts for p in files}
    names = {p: p for p in policies if p in POLICY_NAMES}
    for p in files:
        k = 1
        while k < len(parts[p]) and any(q != p and parts[q][-k:] == parts[p][-k:] for q in files):
            k += 1
        names[p] = str(Path(*parts[p][-k:]))
    return names
