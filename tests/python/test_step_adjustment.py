"""The engine's opt-in step adjustment as Python sees it: the env option and the evaluation
flags. Off (the default) changes nothing, not even a results file's key; on, it changes the
episode of a push; bad values are refused with the option named before any episode runs.
The engine's own geometry is tested in C++ (tests/cpp/test_step_adjustment.cpp)."""
import json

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


@pytest.mark.parametrize("field, value", [("step_adjustment_gain", 2.5), ("step_adjustment_max_m", 0.0),
                                          ("step_adjustment_deadband_m", -0.1)])
def test_a_training_config_refuses_a_bad_step_adjustment_naming_the_field(field, value):
    from cpgwalk.rl.config import ConfigError, TrainConfig
    with pytest.raises(ConfigError, match=field) as e:
        TrainConfig(**{field: value}).validate()
    assert e.value.field == field


def test_a_run_trains_with_the_step_adjustment_it_names():
    from cpgwalk.rl.config import TrainConfig
    from cpgwalk.rl.trainer import make_env
    config = TrainConfig(scenario="a", num_envs=1, push_force_n=300.0,
                         step_adjustment_gain=0.5, step_adjustment_deadband_m=0.03).validate()
    env = make_env(config)
    reference = BatchedEnv("a", 1, 1, config.seed, push_force_n=300.0, step_adjustment_gain=0.5,
                           step_adjustment_max_m=0.08, step_adjustment_deadband_m=0.03)
    policy = BaselinePolicy()
    a, b = env.reset(9), reference.reset(9)
    for _ in range(150):
        a, b = env.step(policy(a)).observations, reference.step(policy(b)).observations
    assert np.array_equal(a, b)
    off = BatchedEnv("a", 1, 1, config.seed, push_force_n=300.0)
    c = off.reset(9)
    for _ in range(150):
        c = off.step(policy(c)).observations
    assert not np.array_equal(a, c)


def test_evaluate_takes_the_policies_step_adjustment_unless_the_flags_name_one():
    from cpgwalk.evaluation.settings import PolicySpec, take_policies_defaults
    trained = PolicySpec("p", BaselinePolicy(), "p.pt", "d1", trained_physics="dt200_rows",
                         trained_step_adjustment=(0.5, 0.08, 0.03))
    plain = PolicySpec("q", BaselinePolicy(), "q.pt", "d2", trained_physics="dt200_rows",
                       trained_step_adjustment=(0.0, 0.08, 0.03))
    s = EvalSettings().validate()
    taken = take_policies_defaults(s, [trained], given=set())
    assert (s.step_adjustment_gain, s.step_adjustment_max_m, s.step_adjustment_deadband_m) == (0.5, 0.08, 0.03)
    assert any("step adjustment gain 0.5" in t for t in taken)
    s = EvalSettings().validate()
    take_policies_defaults(s, [trained], given={"step_adjustment_gain"})
    assert s.step_adjustment_gain == 0.0  # the flag given (here its default, 0: off) wins
    with pytest.raises(ValueError, match="different step adjustments"):
        take_policies_defaults(EvalSettings().validate(), [trained, plain], given=set())


def test_play_runs_the_engine_with_the_adjustment_it_is_given(capsys):
    from cpgwalk.cli import main
    common = ["play", "--policy", "baseline", "--scenario", "a", "--seconds", "6", "--push-force-n", "300",
              "--seed", "2", "--json"]
    assert main(common) == 0
    off = json.loads(capsys.readouterr().out)
    assert off["step_adjustment"] is None
    assert main(common + ["--step-adjustment-gain", "0.5"]) == 0
    on = json.loads(capsys.readouterr().out)
    assert on["step_adjustment"] == {"gain": 0.5, "max_m": 0.08, "deadband_m": 0.03}
    assert (on["path_m"], on["reward"]) != (off["path_m"], off["reward"])


def test_a_table_run_with_the_adjustment_says_so(tmp_path):
    from cpgwalk.cli import main
    quick = ["evaluate", "--policy", "baseline", "--scenario", "a", "--push-force-n", "0", "--episodes", "1",
             "--cap-s", "0.2", "--num-envs", "1", "--quiet"]
    assert main(quick + ["--markdown", str(tmp_path / "on.md"), "--step-adjustment-gain", "0.5"]) == 0
    assert main(quick + ["--markdown", str(tmp_path / "off.md")]) == 0
    assert "the engine's step adjustment at gain 0.5, deadband 0.03 m" in (tmp_path / "on.md").read_text()
    assert "step adjustment" not in (tmp_path / "off.md").read_text()


def _shipped_with(tmp_path, name: str, **config):
    """The shipped policy file with its config edited, as a run trained with `config` saves it."""
    torch = pytest.importorskip("torch")
    from cpgwalk.paths import SHIPPED_POLICIES
    from cpgwalk.rl.checkpoint import save_atomic
    d = torch.load(SHIPPED_POLICIES["robust"].path, weights_only=True)
    d["config"].update(config)
    path = tmp_path / f"{name}.pt"
    save_atomic(d, path)  # with the checksum of its new content
    return path


def test_an_export_records_the_step_adjustment_only_when_it_is_on(tmp_path):
    import cpgwalk
    from cpgwalk.paths import SHIPPED_POLICIES
    from cpgwalk.rl.export import export_mlp_text
    shipped = SHIPPED_POLICIES["robust"].path
    # Off (every policy before the adjustment existed, and one trained with gain 0): the
    # export is the format 2 file it always was, byte for byte.
    for path in (shipped, _shipped_with(tmp_path, "off", step_adjustment_gain=0.0, step_adjustment_max_m=0.2)):
        text = export_mlp_text(path, tmp_path / f"{path.stem}.txt")
        assert text.read_bytes() == shipped.with_suffix(".txt").read_bytes()
        assert cpgwalk._core.MlpPolicy(str(text)).step_adjustment[0] == 0.0
    # On: format 3, the field after the physics, read back by the C++ reader.
    on = export_mlp_text(_shipped_with(tmp_path, "on", step_adjustment_gain=0.5, step_adjustment_max_m=0.08,
                                       step_adjustment_deadband_m=0.03), tmp_path / "on.txt")
    first, header, rest = on.read_text().split("\n", 2)
    assert first == "cpgwalk-mlp 3"
    assert header.endswith(" physics dt200_rows step_adjustment 0.5 0.08 0.03")
    assert "\n".join(["cpgwalk-mlp 2", header.replace(" step_adjustment 0.5 0.08 0.03", ""), rest]) == \
        shipped.with_suffix(".txt").read_text()
    assert cpgwalk._core.MlpPolicy(str(on)).step_adjustment == (0.5, 0.08, 0.03)


def test_the_reader_refuses_a_bad_step_adjustment_naming_the_file_and_the_field(tmp_path):
    import cpgwalk
    from cpgwalk.paths import SHIPPED_POLICIES
    first, header, rest = SHIPPED_POLICIES["robust"].path.with_suffix(".txt").read_text().split("\n", 2)
    bad = tmp_path / "bad.txt"
    bad.write_text("\n".join(["cpgwalk-mlp 3", header + " step_adjustment 0.5 0.7 0.03", rest]))
    with pytest.raises(ValueError, match=r"bad.txt: line 2: step_adjustment max_m = 0.7 is outside the accepted "
                                         r"\(0, 0.5\] m"):
        cpgwalk._core.MlpPolicy(str(bad))


def test_play_takes_the_policys_adjustment_unless_a_flag_names_one(tmp_path, capsys):
    """evaluate's rule: no step-adjustment flag, the policy's own; any of them, the flags (the
    others at their defaults), so a deadband alone does not silently keep the policy's."""
    from cpgwalk.cli import main
    trained = _shipped_with(tmp_path, "sa", step_adjustment_gain=0.5, step_adjustment_deadband_m=0.04)
    common = ["play", "--policy", str(trained), "--scenario", "a", "--seconds", "0.5", "--json"]

    def played(*flags):
        assert main(common + list(flags)) == 0
        return json.loads(capsys.readouterr().out)["step_adjustment"]

    assert played() == {"gain": 0.5, "max_m": 0.08, "deadband_m": 0.04}
    assert played("--step-adjustment-deadband-m", "0.05") is None  # the gain's default, 0: off
    assert played("--step-adjustment-gain", "0.5", "--step-adjustment-max-m", "0.05") == {
        "gain": 0.5, "max_m": 0.05, "deadband_m": 0.03}
