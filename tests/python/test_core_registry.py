"""The registries the C++ core declares once and binds for Python: scenarios (letter,
name, Gymnasium id), physics presets with every field, the engine rate and the derived
physics steps per update, and per-entry observation scales."""
import math

import pytest

import cpgwalk
from cpgwalk import _core


def test_scenario_registry_matches_the_scenario_list_and_the_gym_ids():
    reg = _core.SCENARIO_REGISTRY
    assert [s["letter"] for s in reg] == list(_core.SCENARIOS) == ["a", "b", "c", "d"]
    assert [s["name"] for s in reg] == ["flat", "uneven", "tilting", "islands"]
    # The scenario's part of the ids; COMAN's robot file gives the robot's (Coman).
    assert {s["letter"]: f"cpgwalk/Coman-{s['gym_name']}-v0" for s in reg} == cpgwalk.ENV_IDS
    assert all(s["doc"] for s in reg)


@pytest.mark.parametrize("entry", _core.SCENARIO_REGISTRY, ids=lambda s: s["letter"])
def test_a_world_accepts_letter_and_name(entry):
    for key in (entry["letter"], entry["name"]):
        assert cpgwalk.World(key, 0).scenario == entry["letter"]


def test_physics_presets_carry_every_setting():
    assert list(_core.PHYSICS_PRESETS) == ["default", "iterations20", "anchor", "dt200_rows", "dt200_pruned",
                                           "dt200_fast"]
    d = _core.physics_settings()
    assert not d["friction_anchor"] and not d["servo_rows_on_legs"] and not d["servo_rows_from_mass_matrix"]
    assert d["articulated_warmstarting_factor"] == 0.0 and d["global_cfm"] == 0.0
    assert d["time_step_s"] == _core.DEFAULT_TIME_STEP_S
    assert d["solver_iterations"] == _core.DEFAULT_SOLVER_ITERATIONS
    # The servo gains are the robot's (robots/coman.toml), no preset's.
    assert not any("servo" in k and not k.startswith("servo_rows_") for k in d)
    it20 = _core.physics_settings("iterations20")
    assert it20["solver_iterations"] == 20
    assert {k: v for k, v in it20.items() if k != "solver_iterations"} == \
        {k: v for k, v in d.items() if k != "solver_iterations"}
    # Each other preset differs from its parent in the fields it names, and only there.
    def differs(preset, parent):
        a, b = _core.physics_settings(preset), _core.physics_settings(parent)
        return {k for k in a if a[k] != b[k]}
    assert differs("anchor", "default") == {"friction_anchor"}
    assert differs("dt200_rows", "anchor") == {"time_step_s", "solver_iterations", "servo_rows_on_legs",
                                               "articulated_warmstarting_factor", "global_cfm"}
    assert differs("dt200_pruned", "dt200_rows") == {"self_collision_below_knees_only",
                                                     "robot_ignores_floor_under_terrain"}
    assert differs("dt200_fast", "dt200_pruned") == {"servo_rows_from_mass_matrix"}
    with pytest.raises(ValueError, match="accepted: default, iterations20, anchor"):
        _core.physics_settings("moon")


def test_physics_steps_per_update_are_derived_from_the_two_time_steps():
    assert _core.DEFAULT_PHYSICS_PRESET == "default" == _core.PHYSICS_PRESETS[0]
    for bad in (0.0, -0.001, float("nan"), 0.02):
        with pytest.raises(ValueError, match=r"physics time step must be in \(0, 0.01"):
            _core.physics_steps_per_update(bad)
    assert _core.ENGINE_UPDATE_PERIOD_S == 0.005
    assert _core.physics_steps_per_update(_core.DEFAULT_TIME_STEP_S) == 2
    assert _core.physics_steps_per_update(1 / 800) == 4
    assert _core.physics_steps_per_update(_core.MAX_TIME_STEP_S) == 1
    world = cpgwalk.World("a", 0)
    assert _core.WalkController(world).physics_steps_per_update == 2
    fine = cpgwalk.World("a", 0, time_step_s=1 / 800)
    ctl = _core.WalkController(fine)
    assert ctl.physics_steps_per_update == 4
    assert ctl.update_period_s == pytest.approx(_core.ENGINE_UPDATE_PERIOD_S)
    assert _core.WalkController(world, physics_steps_per_update=3).physics_steps_per_update == 3
    with pytest.raises(ValueError, match="physics_steps_per_update"):
        _core.WalkController(world, physics_steps_per_update=0)


def test_one_bound_on_the_time_step():
    cpgwalk.World("a", 0, time_step_s=_core.MAX_TIME_STEP_S)
    with pytest.raises(ValueError, match="time_step_s must be in"):
        cpgwalk.World("a", 0, time_step_s=1.5 * _core.MAX_TIME_STEP_S)


def test_one_thread_cap():
    with pytest.raises(ValueError, match=f"threads must be in \\[1, {_core.MAX_THREADS}\\]"):
        _core.bench_physics("a", cpgwalk.coman_urdf(), 0.01, threads=_core.MAX_THREADS + 1)


def test_observation_blocks_give_per_entry_scales():
    for b in _core.OBSERVATION_BLOCKS + _core.ACTION_BLOCKS:
        assert len(b["scales"]) == b["size"], b["name"]
        if len(set(b["scales"])) == 1:
            assert b["scale"] == b["scales"][0], b["name"]
        else:
            assert math.isnan(b["scale"]), b["name"]
    by_name = {b["name"]: b for b in _core.OBSERVATION_BLOCKS}
    assert by_name["right_foot"]["scales"] == by_name["left_foot"]["scales"] == [1.0, 10.0, 10.0]
    assert by_name["joint_vel"]["scale"] == 0.1 and by_name["gyro"]["scale"] == 0.25
    assert [b["scales"] for b in _core.ACTION_BLOCKS] == \
        [list(_core.ACTION_SCALES[b["offset"]:b["offset"] + b["size"]]) for b in _core.ACTION_BLOCKS]
