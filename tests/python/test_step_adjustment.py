"""The engine's opt-in step adjustment as Python sees it: the env option and the evaluation
flags. Off (the default) changes nothing, not even a results file's key; on, it changes the
episode of a push; bad values are refused with the option named before any episode runs.
The engine's own geometry is tested in C++ (tests/cpp/test_step_adjustment.cpp)."""
import numpy as np
import pytest

from cpgwalk.envs import MAX_STEP_ADJUSTMENT_GAIN, BatchedEnv, BaselinePolicy
from cpgwalk.evaluation.settings import EvalSettings


def pushed_walk(steps=200, **options):
    """The baseline walking (a) with a 300 N push every second: observations of env 0."""
    env = BatchedEnv("a", 1, 1, 0, push_force_n=300.0, push_interval_s=1.0, observation_noise=0.0, **options)
    policy = BaselinePolicy()
    obs = env.reset(3)
    seen = []
    for _ in range(steps):
        r = env.step(policy(obs))
        obs = r.observations
        seen.append(obs[0].copy())
    return np.array(seen)


def test_off_is_the_engine_without_it_and_on_moves_the_feet():
    default = pushed_walk()
    assert np.array_equal(pushed_walk(step_adjustment_gain=0.0, step_adjustment_max_m=0.08), default)
    on = pushed_walk(step_adjustment_gain=0.5, step_adjustment_max_m=0.08, step_adjustment_deadband_m=0.03)
    assert not np.array_equal(on, default)
    assert np.isfinite(on).all()


@pytest.mark.parametrize("option, value", [("step_adjustment_gain", MAX_STEP_ADJUSTMENT_GAIN + 0.5),
                                           ("step_adjustment_gain", -0.1),
                                           ("step_adjustment_max_m", 0.6),
                                           ("step_adjustment_deadband_m", -0.01)])
def test_the_env_refuses_a_bad_setting_naming_it(option, value):
    with pytest.raises(ValueError, match="step_adjustment"):
        BatchedEnv("a", 1, 1, 0, **{"step_adjustment_gain": 0.5, option: value})


def test_a_results_file_key_is_unchanged_while_it_is_off():
    off = EvalSettings().validate().key()
    assert not any(k.startswith("step_adjustment") for k in off)
    on = EvalSettings(step_adjustment_gain=0.5).validate().key()
    assert on["step_adjustment_gain"] == 0.5 and on["step_adjustment_deadband_m"] == 0.03
    assert {k: v for k, v in on.items() if not k.startswith("step_adjustment")} == off


@pytest.mark.parametrize("field, value, flag", [("step_adjustment_gain", 3.0, "--step-adjustment-gain"),
                                                ("step_adjustment_max_m", 0.0, "--step-adjustment-max-m"),
                                                ("step_adjustment_deadband_m", float("nan"),
                                                 "--step-adjustment-deadband-m")])
def test_evaluate_refuses_a_bad_flag_naming_it(field, value, flag):
    with pytest.raises(ValueError, match=flag):
        EvalSettings(**{field: value}).validate()
