"""Bad input raises a Python exception that names the problem; nothing crashes."""
import io

import numpy as np
import pytest

import cpgwalk


def test_missing_model_file_names_the_file(tmp_path):
    path = tmp_path / "nope.urdf"
    with pytest.raises(cpgwalk.ModelError, match="nope.urdf"):
        cpgwalk.World("a", 0, model_path=str(path))


def test_malformed_model_names_file_and_element(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text('<robot name="r"><link name="a"><inertial><mass value="x"/>'
                    '<inertia ixx="1" iyy="1" izz="1"/></inertial></link></robot>')
    with pytest.raises(cpgwalk.ModelError, match=r"bad\.urdf.*<mass>.*value"):
        cpgwalk.World("a", 0, model_path=str(path))
    path.write_text("<robot><link")
    with pytest.raises(cpgwalk.ModelError, match="XML"):
        cpgwalk.World("a", 0, model_path=str(path))


def test_model_error_is_a_value_error():
    assert issubclass(cpgwalk.ModelError, ValueError)


def test_unknown_scenario():
    with pytest.raises(ValueError, match="unknown scenario 'z'.*flat"):
        cpgwalk.World("z", 0)


def test_wrong_shape_dtype_and_nonfinite_targets(world):
    with pytest.raises(ValueError, match=r"targets: expected shape \(23,\), got \(22,\)"):
        world.set_joint_targets(np.zeros(22))
    with pytest.raises(ValueError, match=r"expected shape \(23,\), got \(23, 1\)"):
        world.set_joint_targets(np.zeros((23, 1)))
    with pytest.raises(TypeError, match="dtype"):
        world.set_joint_targets(np.array(["a"] * 23))
    bad = np.zeros(23)
    bad[4] = np.nan
    with pytest.raises(ValueError, match=r"targets\[4\] is not finite"):
        world.set_joint_targets(bad)
    bad[4] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        world.set_joint_targets(bad)


def test_gains_and_forces_out_of_range(world):
    n = world.num_joints
    with pytest.raises(ValueError, match=r"kp \(N m/rad\)\[0\]"):
        world.set_joint_gains(np.full(n, -1.0), np.ones(n))
    with pytest.raises(ValueError, match="kd"):
        world.set_joint_gains(np.full(n, 40.0), np.full(n, 2e4))
    with pytest.raises(ValueError, match="effort_limits"):
        world.set_effort_limits(np.full(n, 1e6))
    with pytest.raises(ValueError, match="push force"):
        world.push([1e6, 0, 0], 0.1)
    with pytest.raises(ValueError, match="duration"):
        world.push([100, 0, 0], 0.0)
    with pytest.raises(ValueError, match=r"force_world_n: expected shape \(3,\)"):
        world.push([100, 0], 0.1)
    with pytest.raises(ValueError, match="not finite"):
        world.push([np.nan, 0, 0], 0.1)


def test_bad_settings():
    with pytest.raises(ValueError, match="time_step_s"):
        cpgwalk.World("a", 0, time_step_s=-1.0)
    with pytest.raises(ValueError, match="solver_iterations"):
        cpgwalk.World("a", 0, solver_iterations=0)
    with pytest.raises(ValueError, match="observation_noise"):
        cpgwalk.World("a", 0, observation_noise=1.5)
    with pytest.raises(ValueError, match="step count"):
        cpgwalk.World("a", 0).step(-3)


# ---- bounds and types: each kind of bad input names itself and its accepted range -----

def test_resource_bounds_fail_before_any_work():
    from cpgwalk import envs
    # 10**9 envs used to grow past 15 GB; 100000 threads used to hang the machine.
    with pytest.raises(ValueError, match=r"num_envs = 1000000000 is outside \[1, 1024\]"):
        envs.BatchedEnv("a", num_envs=10 ** 9)
    with pytest.raises(ValueError, match=r"num_threads = 100000 is outside \[1, 64\]"):
        envs.BatchedEnv("a", num_envs=1, num_threads=100000)
    assert (envs.MAX_ENVS, envs.MAX_THREADS) == (1024, 64)


def test_engine_update_bounds():
    engine = cpgwalk.WalkEngine()
    engine.set_walking(True)
    for dt in (1e300, 1e9, 0.06):  # 1e300 used to loop for ever, 1e9 for 15 s
        with pytest.raises(ValueError, match=r"dt_s = .* is outside \(0, 0.05\] s"):
            engine.update(dt)
    # Used to return joint targets of 300,000 rad with the IK reporting success.
    with pytest.raises(ValueError, match=r"roll_rad = 1e\+06 is outside \[-3.14159, 3.14159\] rad"):
        engine.update(0.005, roll_rad=1e6)
    with pytest.raises(ValueError, match=r"pitch_rate_rad_s = -100 is outside \[-35, 35\] rad/s"):
        engine.update(0.005, pitch_rate_rad_s=-100)
    assert np.all(np.abs(engine.update(0.005, roll_rad=0.1).joint_targets_rad) < 3)


@pytest.mark.parametrize("g", [float("nan"), -1e9, 1e9])
def test_gravity_outside_its_range(g):
    with pytest.raises(ValueError, match=r"gravity_mps2 must be in \[0, 30\] m/s\^2"):
        cpgwalk.World("a", 0, gravity_mps2=g)


def test_seeds_types_and_keywords_name_the_argument():
    from cpgwalk import envs
    range_ = r"\[0, 2\*\*64 - 1\]"
    with pytest.raises(ValueError, match=rf"seed = -1 is outside {range_}"):
        envs.BatchedEnv("a", seed=-1)
    with pytest.raises(ValueError, match=rf"seed = -1 is outside {range_}"):
        cpgwalk.World("a", -1)
    env = envs.BatchedEnv("a", num_envs=2)
    with pytest.raises(ValueError, match=rf"seed = -1 is outside {range_}"):
        env.reset(-1)
    with pytest.raises(ValueError, match=rf"seed = {2 ** 80} is outside {range_}"):
        env.reset(2 ** 80)
    with pytest.raises(TypeError, match=rf"seed: expected an integer in {range_}, got float 1.5"):
        env.reset(1.5)
    with pytest.raises(TypeError, match="push_force_n: expected a number, got str '300'"):
        envs.BatchedEnv("a", push_force_n="300")
    with pytest.raises(TypeError, match=r"num_envs: expected an integer in \[1, 1024\], got bool True"):
        envs.BatchedEnv("a", num_envs=True)
    with pytest.raises(TypeError, match="unknown keyword.*push_forse_n; accepted: .*push_force_n"):
        envs.BatchedEnv("a", push_forse_n=300)
    with pytest.raises(TypeError, match="unknown keyword.*gravty; accepted: .*gravity_mps2"):
        cpgwalk.World("a", 0, gravty=9.81)


def test_action_shape_and_env_index_are_named():
    from cpgwalk import envs
    env = envs.BatchedEnv("a", num_envs=2)
    env.reset(0)
    with pytest.raises(ValueError, match=r"actions: expected shape \(2, 32\) .*, got \(3, 32\)"):
        env.step(np.zeros((3, 32), np.float32))
    with pytest.raises(ValueError, match=r"got \(32,\)"):
        env.step(np.zeros(32, np.float32))
    with pytest.raises(IndexError, match=r"env index -1 is outside \[0, 1\] \(num_envs = 2\)"):
        env.robot_xy_yaw(-1)
    with pytest.raises(IndexError, match=r"env index 2 is outside"):
        env.objective(2)


def test_engine_command_beyond_the_limits_is_an_error_not_clamped():
    engine = cpgwalk.WalkEngine()
    with pytest.raises(ValueError, match=r"step_length_m = 15 is outside \[-0.06, 0.08\]"):
        engine.set_command(cpgwalk.WalkCommand(step_length_m=15))
    with pytest.raises(ValueError, match=r"duration_s = -0.3 is outside \[0.2, 0.5\]"):
        engine.set_command(cpgwalk.WalkCommand(duration_s=-0.3))
    engine.set_command(cpgwalk.WalkCommand(step_length_m=0.08))  # the bound itself is allowed
    assert engine.command_target.step_length_m == 0.08


def test_readme_ik_example_at_full_stretch():
    for side in (cpgwalk.Foot.LEFT, cpgwalk.Foot.RIGHT):
        ik = cpgwalk.leg_ik(cpgwalk.leg_fk(np.zeros(6), side), side)
        assert ik.ok, ik.failure
        np.testing.assert_allclose(ik.angles_rad, 0.0, atol=1e-6)


# ---- policy and checkpoint files that are empty, cut short, garbage or mismatched ------

def _shipped_policy_bytes() -> bytes:
    from cpgwalk.paths import SHIPPED_POLICY
    return SHIPPED_POLICY.read_bytes()


def test_bad_policy_files_are_named(tmp_path):
    torch = pytest.importorskip("torch")
    from cpgwalk.rl.policy_file import LoadedPolicy
    good = _shipped_policy_bytes()
    cases = {"empty.pt": (b"", "empty file, not a cpgwalk policy file"),
             "cut.pt": (good[: len(good) // 2], "not a readable cpgwalk policy file \\(truncated"),
             "garbage.pt": (b"\x89PNG not a policy at all" * 10, "not a readable cpgwalk policy file")}
    for name, (data, message) in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(ValueError, match=rf"{name}: {message}"):
            LoadedPolicy(tmp_path / name)
    d = torch.load(io.BytesIO(good), weights_only=False)
    d["obs_size"] = 99
    torch.save(d, tmp_path / "mismatched.pt")
    with pytest.raises(ValueError, match=r"mismatched.pt: weights do not fit the policy it declares "
                                         r"\(99 observations, 32 actions"):
        LoadedPolicy(tmp_path / "mismatched.pt")
    torch.save({"agent": {}, "rng": {}}, tmp_path / "checkpoint.pt")
    with pytest.raises(ValueError, match="checkpoint.pt: not a cpgwalk policy file"):
        LoadedPolicy(tmp_path / "checkpoint.pt")


def test_bad_checkpoints_are_named(tmp_path):
    torch = pytest.importorskip("torch")
    from cpgwalk.rl import checkpoint as ckpt
    (tmp_path / "empty.pt").write_bytes(b"")
    with pytest.raises(ValueError, match="empty.pt: empty file, not a cpgwalk checkpoint"):
        ckpt.load(tmp_path / "empty.pt")
    (tmp_path / "garbage.pt").write_bytes(b"garbage" * 100)
    with pytest.raises(ValueError, match="garbage.pt: not a readable cpgwalk checkpoint"):
        ckpt.load(tmp_path / "garbage.pt")
    torch.save({"agent": {}}, tmp_path / "partial.pt")
    with pytest.raises(ValueError, match="partial.pt: not a cpgwalk checkpoint \\(missing rng, updates_done"):
        ckpt.load(tmp_path / "partial.pt")


def test_the_cpp_policy_reader_names_the_line_and_the_sizes(tmp_path):
    path = tmp_path / "cut.txt"
    path.write_text("cpgwalk-mlp 1\nobs_size 100 act_size 32 activation tanh layers 2 clip 10 epsilon 1e-8\n"
                    "mean 0 0 0\n")
    with pytest.raises(ValueError, match=r"cut.txt: truncated after line 3: mean needs 100 numbers, "
                                         r"the file ends after 3"):
        cpgwalk._core.MlpPolicy(str(path))
    path.write_text("")
    with pytest.raises(ValueError, match="empty file"):
        cpgwalk._core.MlpPolicy(str(path))


def test_a_string_parameter_value_names_the_parameter():
    engine = cpgwalk.WalkEngine()
    with pytest.raises(TypeError, match="com_height: expected a number, got str '0.5'"):
        engine.parameters["com_height"] = "0.5"
    with pytest.raises(TypeError, match="arm_swing: expected a number, got bool True"):
        cpgwalk.WalkParameters({"arm_swing": True})
    engine.parameters["com_height"] = 0.5
    assert engine.parameters["com_height"] == 0.5
