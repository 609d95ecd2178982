"""The Python face of the simulator: shapes, sensors, the model, threads."""
import threading

import numpy as np
import pytest

import cpgwalk
from cpgwalk import envs


def test_model_is_queryable(world):
    assert world.joint_names == list(cpgwalk.JOINT_NAMES)
    assert len(cpgwalk.JOINT_NAMES) == 23
    assert world.lower_limits.shape == (23,) and world.upper_limits.shape == (23,)
    assert np.all(world.lower_limits < world.upper_limits)
    assert world.total_mass_kg == pytest.approx(32.05386, abs=1e-4)
    assert sum(world.body_masses_kg.values()) == pytest.approx(world.total_mass_kg)
    assert set(cpgwalk.SCENARIOS) == {"a", "b", "c", "d"}


def test_sensors_are_numpy_arrays_of_the_right_shape(world):
    world.step(200)
    s = world.sensors()
    assert s["joint_pos_rad"].shape == (23,)
    assert s["joint_vel_rad_s"].shape == (23,)
    assert s["joint_torque_nm"].shape == (23,)
    assert s["imu_orientation_xyzw"].shape == (4,)
    assert s["imu_angular_velocity_rad_s"].shape == (3,)
    assert s["imu_linear_acceleration_mps2"].shape == (3,)
    for foot in ("right_foot", "left_foot"):
        assert s[foot]["in_contact"]
        assert s[foot]["force_world_n"].shape == (3,)
        assert s[foot]["cop_world_m"].shape == (3,)
    b = world.base_state()
    assert b["position_m"].shape == (3,) and b["orientation_xyzw"].shape == (4,)
    assert world.time_s == pytest.approx(200 * world.time_step_s)


def test_targets_move_the_joints(world):
    q = np.array(cpgwalk.NOMINAL_POSE_RAD)
    q[cpgwalk.JOINT_NAMES.index("RElbj")] = -1.2
    world.set_joint_targets(q)
    world.step(400)
    assert world.joint_positions[cpgwalk.JOINT_NAMES.index("RElbj")] == pytest.approx(-1.2, abs=0.02)


def test_observation_noise_is_multiplicative_and_seeded():
    a = cpgwalk.World("a", 3, observation_noise=0.1)
    b = cpgwalk.World("a", 3, observation_noise=0.1)
    a.step(100), b.step(100)
    clean, noisy = a.sensors()["joint_pos_rad"], a.sensors(noisy=True)["joint_pos_rad"]
    ratio = noisy[clean != 0] / clean[clean != 0]
    assert np.all((ratio >= 0.9) & (ratio <= 1.1)) and not np.allclose(ratio, 1.0)
    b.sensors()
    np.testing.assert_array_equal(noisy, b.sensors(noisy=True)["joint_pos_rad"])


def test_push_moves_the_robot(world):
    world.step(100)
    x0 = world.base_state()["position_m"][0]
    world.push([300.0, 0.0, 0.0], 0.025)
    assert world.push_active
    world.step(100)
    assert world.base_state()["linear_velocity_mps"][0] > 0.05 or \
        world.base_state()["position_m"][0] - x0 > 0.005


def test_every_scenario_builds_with_regions():
    for s in cpgwalk.SCENARIOS:
        w = cpgwalk.World(s, 1)
        regions = w.objective_regions()
        assert regions and all(x0 < x1 and y0 < y1 for x0, x1, y0, y1 in regions)
        x, y, _ = w.base_state()["position_m"]
        assert any(x0 <= x <= x1 and y0 <= y <= y1 for x0, x1, y0, y1 in regions)
        assert np.isfinite(w.terrain_height(x, y))


def test_island_water_is_detected():
    w = cpgwalk.World("d", 0)
    w.step(50)
    assert not w.touching_water()
    # Drop the robot into the sea off the island's edge: it must touch the water.
    w2 = cpgwalk.World("d", 0, gravity_mps2=9.81)
    w2.push([0.0, 800.0, 0.0], 0.4)  # 320 N s: enough to carry it 2.5 m sideways off the shore
    for _ in range(400):
        w2.step(5)
        if w2.touching_water():
            break
    assert w2.touching_water()


def test_step_releases_the_gil_and_threads_match_sequential():
    def run(seed, out):
        w = cpgwalk.World("b", seed)
        w.step(800)
        out[seed] = w.base_state()["position_m"].copy()

    seq, par = {}, {}
    for s in (1, 2):
        run(s, seq)
    threads = [threading.Thread(target=run, args=(s, par)) for s in (1, 2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    for s in (1, 2):
        np.testing.assert_array_equal(seq[s], par[s])


def test_physics_presets_select_the_solver_settings():
    assert cpgwalk.PHYSICS_PRESETS == ["default", "iterations20", "anchor", "dt200_rows", "dt200_pruned",
                                       "dt200_fast"]
    assert cpgwalk.World("a", 0).solver_iterations == cpgwalk.DEFAULT_SOLVER_ITERATIONS
    assert cpgwalk.World("a", 0, physics_preset="iterations20").solver_iterations == 20
    # An explicit field overrides the preset.
    assert cpgwalk.World("a", 0, physics_preset="iterations20", solver_iterations=12).solver_iterations == 12
    with pytest.raises(ValueError, match=r"unknown physics preset 'fast' \(accepted: default, iterations20, anchor, "
                                         r"dt200_rows, dt200_pruned, dt200_fast\)"):
        cpgwalk.World("a", 0, physics_preset="fast")
    with pytest.raises(ValueError, match="unknown physics preset"):
        envs.BatchedEnv("a", 1, 1, 0, physics_preset="fast")


def test_the_presets_simulate_differently_and_each_reproducibly():
    def walk(preset):
        env = envs.BatchedEnv("b", 1, 1, 3, physics_preset=preset)
        env.reset(3)
        for _ in range(50):
            env.step(np.zeros((1, envs.ACTION_SIZE), np.float32))
        return env.robot_xy_yaw(0)
    a, b = walk("default"), walk("iterations20")
    np.testing.assert_array_equal(a, walk("default"))
    assert not np.array_equal(a, b)
    assert np.abs(a - b).max() < 0.05  # the same walk, 1 s of it


def test_contact_counts_tell_the_solver_rows_apart():
    """Standing, each flat sole is one manifold of four points; pushed over, the points
    move to other bodies, as the fall detector's non-foot contact says."""
    w = cpgwalk.World("a", 1)
    w.step(800)
    assert w.contact_counts() == {"manifolds": 2, "foot_points": 8, "other_robot_points": 0, "self_points": 0,
                                  "environment_points": 0}
    w.push(np.array([300.0, 0.0, 0.0]), 0.3, np.zeros(3))
    w.step(1600)
    c = w.contact_counts()
    assert w.non_foot_contact() and c["other_robot_points"] > 0
