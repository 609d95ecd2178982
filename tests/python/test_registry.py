"""The facts Python declares beside the C++ core agree with it: the scenario registry
covers the core's scenarios, the preset names are the core's, and the keyword lists of
World and BatchedEnv (which name a misspelled keyword) are the bindings' keywords."""
import re

import gymnasium
import pytest

import cpgwalk
from cpgwalk import _core, envs
from cpgwalk.envs import registry


def keywords(signature_doc: str) -> list[str]:
    """The keyword-only parameters of a pybind11 signature line: the names after '*,'."""
    line = signature_doc.strip().splitlines()[0]
    kw = line[line.index("*,") + 2:line.rindex(") ->")]
    names, depth, token = [], 0, ""
    for ch in kw:  # split at top-level commas (types like Annotated[..., ...] hold commas)
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            names.append(token)
            token = ""
        else:
            token += ch
    names.append(token)
    return [re.match(r"\s*(\w+)", n).group(1) for n in names if n.strip()]


def test_the_scenario_registry_covers_the_cores_scenarios():
    assert registry.SCENARIO_LETTERS == tuple(_core.SCENARIOS) == tuple(cpgwalk.SCENARIOS)
    assert len({s.name for s in registry.SCENARIO_TABLE}) == len(registry.SCENARIO_TABLE)
    for letter, env_id in registry.ENV_IDS.items():
        assert gymnasium.spec(env_id).kwargs == {"scenario": letter, "robot": "coman"}
    assert cpgwalk.ENV_IDS is envs.ENV_IDS is registry.ENV_IDS


def test_the_physics_preset_names_are_the_cores():
    assert registry.PHYSICS_PRESETS == tuple(_core.PHYSICS_PRESETS) == tuple(cpgwalk.PHYSICS_PRESETS)
    assert registry.DEFAULT_PHYSICS_PRESET in registry.PHYSICS_PRESETS
    assert registry.PRE_PRESET_PHYSICS in registry.PHYSICS_PRESETS


@pytest.mark.parametrize("ours,binding", [
    # BatchedEnv's `robot` (a name or a file) reaches the binding resolved, as `robot_file`.
    (tuple("robot_file" if o == "robot" else o for o in envs.ENV_OPTIONS), _core.BatchedEnv.__init__),
    (("model_path",) + cpgwalk.World.OPTIONS, _core.World.__init__),
])
def test_the_keyword_lists_are_the_bindings_keywords(ours, binding):
    assert sorted(ours) == sorted(keywords(binding.__doc__)), binding.__doc__
