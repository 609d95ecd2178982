"""The walk engine and the controller through the bindings: the parameter table, the
engine alone walking at its command, the oscillators, leg IK/FK, WalkController in a
World, and every bad input."""
import gc
import math

import numpy as np
import pytest

import cpgwalk

DT = 0.005


# ---- parameters ---------------------------------------------------------------------

def test_parameter_table_round_trip():
    names = [p["name"] for p in cpgwalk.PARAMETERS]
    assert names == list(cpgwalk.PARAMETER_NAMES) and len(set(names)) == len(names)
    params = cpgwalk.WalkParameters()
    assert list(params) == names and len(params) == len(names)
    for p in cpgwalk.PARAMETERS:
        assert set(p) == {"name", "unit", "default", "lower", "upper", "doc"}
        assert p["lower"] <= p["default"] <= p["upper"] and p["unit"] and p["doc"]
        assert params[p["name"]] == p["default"]
        for v in (p["lower"], p["upper"], 0.5 * (p["lower"] + p["upper"])):
            params[p["name"]] = v
            assert params.get(p["name"]) == v
    assert params.to_dict() == dict(zip(names, params.values))
    copy = cpgwalk.WalkParameters(params.to_dict())
    np.testing.assert_array_equal(copy.values, params.values)
    assert "com_height" in params and "nope" not in params


def test_bad_parameter_values_raise_value_error_naming_the_parameter():
    params = cpgwalk.WalkParameters()
    with pytest.raises(ValueError, match="'com_height'.*outside"):
        params["com_height"] = 2.0
    with pytest.raises(ValueError, match="'zmp_inset'"):
        params.set("zmp_inset", float("nan"))
    with pytest.raises(ValueError, match="'pitch_kp'"):
        params.set("pitch_kp", math.inf)
    with pytest.raises(ValueError, match="unknown walk parameter 'nope'"):
        params["nope"]
    with pytest.raises(ValueError, match="'nope'"):
        cpgwalk.WalkParameters({"nope": 1.0})
    with pytest.raises(ValueError, match="'arm_share'"):
        params.set_clamped("arm_share", float("nan"))
    params.set_clamped("com_height", 9.0)
    assert params["com_height"] == cpgwalk.PARAMETERS[0]["upper"]


def test_engine_parameters_are_live():
    engine = cpgwalk.WalkEngine()
    engine.parameters["torso_pitch"] = 0.1
    assert engine.parameters["torso_pitch"] == 0.1
    with pytest.raises(ValueError, match="'torso_pitch'"):
        engine.parameters["torso_pitch"] = 5.0


# ---- the engine alone ---------------------------------------------------------------

def test_command_from_velocity_and_limits():
    c = cpgwalk.command_from_velocity(0.2, 0.05, 0.1, 0.3)
    assert c.step_length_m == pytest.approx(0.06) and c.step_width_m == pytest.approx(0.03)
    assert c.rotation_rad == pytest.approx(0.06) and c.duration_s == 0.3
    assert c.velocity() == pytest.approx({"vx_mps": 0.2, "vy_mps": 0.05, "vtheta_rad_s": 0.1})
    assert cpgwalk.command_limit_violation(c) is None
    assert "step_length_m" in cpgwalk.command_limit_violation(cpgwalk.WalkCommand(step_length_m=1.0))
    with pytest.raises(ValueError):
        cpgwalk.command_from_velocity(float("nan"), 0.0, 0.0)


def walk(engine, steps):
    """Updates until `steps` more steps have started; returns the outputs."""
    outs, target = [], engine.output.steps + steps
    while True:
        out = engine.update(DT)
        if out.step_started and out.steps > target:
            return outs
        outs.append(out)


def test_engine_alone_walks_at_the_commanded_speed():
    engine = cpgwalk.WalkEngine()
    assert engine.state == cpgwalk.WalkState.IDLE and engine.step_plan is None
    vx, vy = 0.2, 0.05
    engine.set_command(cpgwalk.command_from_velocity(vx, vy, 0.0))
    engine.set_walking(True)
    walk(engine, 30)  # the command filter (gain 0.2 per step) reaches 0.8^30 = 0.1 % of it
    assert engine.command_filtered.step_length_m == pytest.approx(0.06, rel=2e-3)
    outs = walk(engine, 10)
    starts = [o for o in outs if o.step_started]
    assert len(starts) == 10
    assert {o.support_foot for o in starts} == {cpgwalk.Foot.RIGHT, cpgwalk.Foot.LEFT}
    elapsed = len(outs) * DT
    v = (outs[-1].com_m - outs[0].com_m) / elapsed
    assert v[0] == pytest.approx(vx, rel=0.03) and v[1] == pytest.approx(vy, rel=0.1)
    assert {o.state for o in outs} == set(cpgwalk.WalkState.__members__.values()) - {cpgwalk.WalkState.IDLE}
    assert all(o.ik_ok for o in outs) and outs[-1].ik_failures == 0
    q = np.array([o.joint_targets_rad for o in outs])
    assert q.shape == (len(outs), 23) and np.isfinite(q).all()
    # Stopping: back to Idle at the end of the step.
    engine.set_walking(False)
    for _ in range(200):
        engine.update(DT)
    assert engine.state == cpgwalk.WalkState.IDLE


def test_outputs_are_copies_and_the_plan_replays_the_output():
    engine = cpgwalk.WalkEngine()
    engine.set_command(cpgwalk.WalkCommand(step_length_m=0.04))
    engine.set_walking(True)
    first = engine.update(DT)
    com = first.com_m.copy()
    for _ in range(40):
        out = engine.update(DT)
    np.testing.assert_array_equal(first.com_m, com)  # not overwritten by later updates
    plan = engine.step_plan
    local = np.array([plan.com_x.value(out.step_time_s), plan.com_y.value(out.step_time_s)])
    np.testing.assert_allclose(plan.support.transform(local), out.com_m, atol=1e-12)
    zmp = np.array([plan.zmp_x.value(out.step_time_s), plan.zmp_y.value(out.step_time_s)])
    np.testing.assert_allclose(plan.support.transform(zmp), out.zmp_m, atol=1e-12)
    assert plan.fit_iterations > 0 and plan.fit_rms_zmp_error_m >= 0.0


def test_standing_pose_matches_the_idle_output():
    q = cpgwalk.WalkEngine.standing_pose()
    assert q.shape == (23,)
    np.testing.assert_allclose(cpgwalk.WalkEngine().output.joint_targets_rad, q, atol=1e-9)
    crouch = cpgwalk.WalkParameters({"com_height": 0.46})
    knee = cpgwalk.JOINT_NAMES.index("RKneeSag")
    assert cpgwalk.WalkEngine.standing_pose(crouch)[knee] > q[knee]


def test_bad_engine_inputs():
    engine = cpgwalk.WalkEngine()
    with pytest.raises(ValueError, match="roll_rad is not finite"):
        engine.update(DT, roll_rad=float("nan"))
    with pytest.raises(ValueError, match="left_force_n"):
        engine.update(DT, left_force_n=math.inf)
    with pytest.raises(ValueError, match="dt_s"):
        engine.update(0.0)
    with pytest.raises(ValueError):
        engine.set_command(cpgwalk.WalkCommand(step_length_m=float("nan")))


# ---- oscillators --------------------------------------------------------------------

def test_pfs_oscillator_evaluates_arrays_in_cpp():
    osc = cpgwalk.PfsOscillator(math.pi / 0.3, [0.01, 0.02, -0.005], [math.pi / 2, 0.3, 1.0])
    t = np.linspace(0.0, 0.3, 12).reshape(3, 4)
    v = osc.value(t)
    assert v.shape == (3, 4)
    terms = osc.term_values(t)
    assert terms.shape == (3, 3, 4)
    np.testing.assert_allclose(terms.sum(axis=0), v, atol=1e-15)
    np.testing.assert_allclose(osc.term_value(2, t), -0.005 * np.sin(2 * osc.beta_rad_s * t + 1.0))
    assert isinstance(osc.value(0.1), float) and osc.value(0.1) == pytest.approx(v.flat[0] * 0 + osc.value(np.array([0.1]))[0])
    zmp = osc.lipm_zmp(4.0)
    np.testing.assert_allclose(zmp.amplitudes, osc.amplitudes * (1 + (np.arange(3) * osc.beta_rad_s / 4.0) ** 2))
    with pytest.raises(IndexError, match="outside"):
        osc.term_value(3, t)
    with pytest.raises(TypeError, match="dtype"):
        osc.value(np.array(["a"]))
    with pytest.raises(ValueError, match="phases_rad"):
        cpgwalk.PfsOscillator(1.0, [1.0, 2.0], [0.0])


# ---- leg kinematics -----------------------------------------------------------------

@pytest.mark.parametrize("side", [cpgwalk.Foot.RIGHT, cpgwalk.Foot.LEFT])
def test_ik_fk_round_trip(side):
    rng = np.random.default_rng(3)
    for _ in range(20):
        # A bent, reachable leg well inside the limits (IK order: HipSag .. AnkSag).
        q = np.array([rng.uniform(-0.6, 0.3), rng.uniform(-0.1, 0.1) * (1 if side == cpgwalk.Foot.LEFT else -1),
                      rng.uniform(-0.3, 0.3), rng.uniform(0.3, 1.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.4, 0.4)])
        pose = cpgwalk.leg_fk(q, side)
        assert pose.shape == (4, 4)
        res = cpgwalk.leg_ik(pose, side)
        assert res.ok and res.failure == "", res.failure
        np.testing.assert_allclose(res.angles_rad, q, atol=1e-9)
        np.testing.assert_allclose(cpgwalk.leg_fk(res.angles_rad, side), pose, atol=1e-12)


def test_ik_failures_and_bad_matrices():
    far = np.eye(4)
    far[2, 3] = -1.0  # a metre below the hip
    res = cpgwalk.leg_ik(far, cpgwalk.Foot.RIGHT)
    assert not res.ok and not res and "out of reach" in res.failure
    with pytest.raises(ValueError, match=r"sole_in_waist: expected shape \(4, 4\), got \(3, 4\)"):
        cpgwalk.leg_ik(np.eye(4)[:3], cpgwalk.Foot.LEFT)
    bad = np.eye(4)
    bad[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"sole_in_waist\[1, 3\] is not finite"):
        cpgwalk.leg_ik(bad, cpgwalk.Foot.LEFT)
    skew = np.eye(4)
    skew[0, 1] = 0.5
    with pytest.raises(ValueError, match="not a rotation"):
        cpgwalk.leg_ik(skew, cpgwalk.Foot.LEFT)
    with pytest.raises(ValueError, match="bottom row"):
        cpgwalk.leg_ik(np.ones((4, 4)), cpgwalk.Foot.LEFT)
    with pytest.raises(ValueError, match=r"angles_rad: expected shape \(6,\)"):
        cpgwalk.leg_fk(np.zeros(5), cpgwalk.Foot.LEFT)


# ---- the controller in a world ------------------------------------------------------

def test_controller_walks_five_seconds_on_flat_ground():
    world = cpgwalk.World("a", 0)
    ctl = cpgwalk.WalkController(world)
    assert ctl.world is world and ctl.update_period_s == pytest.approx(2 * world.time_step_s)
    ctl.engine.set_command(cpgwalk.command_from_velocity(0.2, 0.0, 0.0))
    ctl.engine.set_walking(True)
    start = world.base_state()["position_m"]
    lowest = start[2]
    for _ in range(int(round(5.0 / ctl.update_period_s))):
        assert ctl.step() == 2
        lowest = min(lowest, world.base_state()["position_m"][2])
    end = world.base_state()["position_m"]
    assert lowest > 0.4, "the base dropped: COMAN fell"
    assert end[0] - start[0] > 0.3 and abs(end[1] - start[1]) < 0.15
    assert world.time_s == pytest.approx(5.0) and not world.diverged
    out = ctl.last_output
    assert out.steps > 10 and out.ik_failures == 0
    np.testing.assert_allclose(ctl.last_targets_rad, out.joint_targets_rad)  # zero residuals
    assert set(ctl.last_sensors) >= {"joint_pos_rad", "right_foot", "imu_orientation_xyzw"}


def test_controller_keeps_its_world_alive():
    ctl = cpgwalk.WalkController(cpgwalk.World("a", 0))
    gc.collect()
    assert ctl.step() == 2 and ctl.world.time_s == pytest.approx(2 * ctl.world.time_step_s)


def test_residuals_are_added_after_ik_and_checked():
    ctl = cpgwalk.WalkController(cpgwalk.World("a", 0), residual_cutoff_hz=0.0)  # unfiltered
    r = np.zeros(23)
    r[cpgwalk.JOINT_NAMES.index("RElbj")] = -0.1
    ctl.set_joint_residuals(r)
    ctl.step()
    np.testing.assert_allclose(ctl.last_targets_rad, ctl.last_output.joint_targets_rad + r)
    np.testing.assert_array_equal(ctl.joint_residuals_rad, r)
    with pytest.raises(ValueError, match=r"joint_residuals_rad: expected shape \(23,\), got \(22,\)"):
        ctl.set_joint_residuals(np.zeros(22))
    with pytest.raises(ValueError, match=r"expected shape \(23,\), got \(23, 1\)"):
        ctl.set_joint_residuals(np.zeros((23, 1)))
    bad = np.zeros(23)
    bad[5] = np.nan
    with pytest.raises(ValueError, match=r"joint_residuals_rad\[5\] is not finite"):
        ctl.set_joint_residuals(bad)
    with pytest.raises(TypeError, match="dtype"):
        ctl.set_joint_residuals(["x"] * 23)
    np.testing.assert_array_equal(ctl.joint_residuals_rad, r)  # a rejected input changes nothing
    ctl.reset()
    np.testing.assert_array_equal(ctl.joint_residuals_rad, np.zeros(23))


def test_residuals_go_through_the_low_pass_filter():
    ctl = cpgwalk.WalkController(cpgwalk.World("a", 0))
    assert ctl.residual_cutoff_hz > 0
    r = np.full(23, 0.01)
    ctl.set_joint_residuals(r)
    ctl.step()
    alpha = 1.0 - math.exp(-2.0 * math.pi * ctl.residual_cutoff_hz * ctl.update_period_s)
    np.testing.assert_allclose(ctl.filtered_residuals_rad, alpha * r, rtol=1e-12)
    np.testing.assert_allclose(ctl.last_targets_rad, ctl.last_output.joint_targets_rad + alpha * r, atol=1e-15)
    with pytest.raises(ValueError, match="residual_cutoff_hz"):
        cpgwalk.WalkController(cpgwalk.World("a", 0), residual_cutoff_hz=-1.0)


def test_plan_frame_is_the_start_pose_in_the_world():
    world = cpgwalk.World("d", 0)  # starts on the left island, away from the origin
    ctl = cpgwalk.WalkController(world)
    start = world.base_state()["position_m"]
    np.testing.assert_allclose(ctl.plan_to_world([0.0, 0.0]), start[:2], atol=0.05)
    p = ctl.plan_in_world
    np.testing.assert_allclose(ctl.plan_to_world([1.0, 0.0]),
                               [p.x_m + math.cos(p.yaw_rad), p.y_m + math.sin(p.yaw_rad)], atol=1e-12)
    with pytest.raises(ValueError, match="point_m"):
        ctl.plan_to_world([0.0, np.nan])


def test_controller_needs_a_robot_spec():
    model = cpgwalk.assets_dir() / "coman" / "coman.urdf"
    world = cpgwalk.World("a", 0, model_path=str(model), coman=False, base_position=[0, 0, 1.0])
    with pytest.raises(ValueError, match="needs a world with a robot spec"):
        cpgwalk.WalkController(world)


def test_controller_step_releases_the_gil_and_threads_match_sequential():
    import threading

    def run(seed, out):
        ctl = cpgwalk.WalkController(cpgwalk.World("b", seed))
        ctl.engine.set_command(cpgwalk.command_from_velocity(0.1, 0.0, 0.0))
        ctl.engine.set_walking(True)
        for _ in range(300):
            ctl.step()
        out[seed] = ctl.world.base_state()["position_m"].copy()

    seq, par = {}, {}
    for s in (1, 2):
        run(s, seq)
    threads = [threading.Thread(target=run, args=(s, par)) for s in (1, 2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    for s in (1, 2):
        np.testing.assert_array_equal(seq[s], par[s])
