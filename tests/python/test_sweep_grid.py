"""`cpgwalk sweep --set FIELD=V1,V2`: any training setting as a grid axis (or set for every
run), typed as `cpgwalk train` types it, a bad field or value refused by name before any
run starts. (Training the runs: test_sweep.py.)"""
import json
import subprocess
import sys

import pytest

from cpgwalk.rl.config import ConfigError
from cpgwalk.rl.sweep import sweep_specs
from cpgwalk.rl.sweep_grid import SETTABLE, grid

BASE = dict(algorithms=["ppo"], steps_per_env=[64], seeds=[0], total_steps=256, scenario="a", num_envs=2,
            weight_msl=0.1, weight_psl=0.01)


def test_values_are_typed_as_the_train_flags_type_them():
    assert grid(["learning_rate=3e-4,1e-3", "hidden=64 64,128", "tensorboard=true",
                 "push_force_n=0 300", "rollout=cpp"]) == {
        "learning_rate": [3e-4, 1e-3], "hidden": [[64, 64], [128]], "tensorboard": [True],
        "push_force_n": [[0.0, 300.0]], "rollout": ["cpp"]}
    assert grid(["observation-noise=0.1"]) == {"observation_noise": [0.1]}  # the flag's spelling too


def test_a_grid_axis_multiplies_the_runs_and_names_them():
    specs = sweep_specs("out", **BASE, axes=grid(["learning_rate=3e-4,1e-3", "observation_noise=0.1"]))
    assert [s["run_dir"] for s in specs] == ["out/ppo-b64-s0-learning_rate0.0003", "out/ppo-b64-s0-learning_rate0.001"]
    assert [s["config"]["learning_rate"] for s in specs] == [3e-4, 1e-3]
    assert all(s["config"]["observation_noise"] == 0.1 for s in specs)  # one value: every run
    # Without --set the runs are those of a sweep before it (a sweep folder resumes).
    plain = sweep_specs("out", **BASE)
    assert [s["run_dir"] for s in plain] == ["out/ppo-b64-s0"]
    assert plain[0]["config"]["checkpoint_every"] == 10 and plain[0]["config"]["num_threads"] == 1
    assert sweep_specs("out", **BASE, axes=grid(["checkpoint_every=3"]))[0]["config"]["checkpoint_every"] == 3


@pytest.mark.parametrize("entry,message", [
    ("learnig_rate=0.1", "--set learnig_rate: not a training setting; the settings --set accepts: "),
    ("seed=1,2", "--set seed: the sweep sets it from --seed"),
    ("symmetry_weight=0.2", "--set symmetry_weight: the sweep sets it from --weight-msl and --weight-psl"),
    ("physics_switches=x", "--set physics_switches: not a training setting"),
    ("epochs=ten", "--set epochs=ten: expected an integer"),
    ("tensorboard=maybe", "--set tensorboard=maybe: expected true or false"),
    ("learning_rate", "--set learning_rate: expected FIELD=VALUE[,VALUE...]"),
    ("epochs=1 2", "--set epochs=1 2: takes one value per run"),
])
def test_a_bad_entry_is_refused_by_name(entry, message):
    with pytest.raises(ValueError) as e:
        grid([entry])
    assert message in str(e.value)
    if "not a training setting" in message:
        assert "learning_rate" in str(e.value) and "observation_noise" in str(e.value)  # the accepted ones


def test_a_value_out_of_range_is_refused_by_field():
    with pytest.raises(ConfigError, match="config field 'learning_rate' = 5.0: must be in"):
        sweep_specs("out", **BASE, axes=grid(["learning_rate=3e-4,5"]))


def test_every_training_setting_can_be_set():
    from cpgwalk.rl.config import TrainConfig
    from cpgwalk.rl.sweep_grid import OWN_FLAGS, RECORDS
    import dataclasses
    assert set(SETTABLE) | set(OWN_FLAGS) | set(RECORDS) == {f.name for f in dataclasses.fields(TrainConfig)}


def test_the_command_refuses_a_bad_set_before_writing(tmp_path):
    out = tmp_path / "sweep"
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "sweep", "--out-dir", str(out), "--set", "lr=0.1"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--set lr: not a training setting" in r.stderr, r.stderr
    assert not out.exists()


def test_set_may_be_given_several_times():
    from cpgwalk.cli import build_parser
    args = build_parser().parse_args(["sweep", "--set", "learning_rate=3e-4,1e-3", "--set", "hidden=64 64",
                                      "epochs=5"])
    assert args.set == ["learning_rate=3e-4,1e-3", "hidden=64 64", "epochs=5"]
    assert grid(args.set) == {"learning_rate": [3e-4, 1e-3], "hidden": [[64, 64]], "epochs": [5]}
