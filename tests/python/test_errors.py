"""Bad input raises a Python exception that names the problem; nothing crashes."""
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
