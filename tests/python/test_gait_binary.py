"""cpgwalk-gait, the standalone C++ gait playback that `pip install .` puts on PATH."""
import csv
import json
import os
import shutil
import subprocess
import sysconfig
from pathlib import Path

import pytest

import cpgwalk

NAME = "cpgwalk-gait"
SCRIPTS_DIR = Path(sysconfig.get_path("scripts"))
ASSETS_DIR = cpgwalk.assets_dir()  # beside the compiled module (also in an editable install)


def gait_binary():
    """The binary on PATH; else the one pip put next to this interpreter (pytest run
    without activating the environment), so the other tests still run."""
    return shutil.which(NAME) or shutil.which(NAME, path=str(SCRIPTS_DIR))


def run(*args, env=None):
    exe = gait_binary()
    assert exe, f"{NAME} is neither on PATH nor in {SCRIPTS_DIR}"
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=300, env=env)


def test_pip_installed_it_into_the_scripts_dir():
    exe = SCRIPTS_DIR / NAME
    assert exe.is_file() and os.access(exe, os.X_OK), f"{exe} missing: reinstall with pip install ."


def test_it_is_on_path_in_the_active_environment():
    on_path = [Path(p).resolve() for p in os.environ.get("PATH", "").split(os.pathsep) if p]
    if SCRIPTS_DIR.resolve() not in on_path:
        pytest.skip(f"the environment's scripts dir {SCRIPTS_DIR} is not on PATH (not activated)")
    found = shutil.which(NAME)
    assert found is not None
    assert Path(found).resolve() == (SCRIPTS_DIR / NAME).resolve()


def expected_columns():
    cols = ["time_s", "state", "support_foot", "phase",
            "cmd_vx_mps", "cmd_vy_mps", "cmd_vtheta_rad_s",
            "plan_vx_mps", "plan_vy_mps", "plan_vtheta_rad_s",
            "com_ref_x_m", "com_ref_y_m", "zmp_ref_x_m", "zmp_ref_y_m"]
    for foot in ("rfoot", "lfoot"):
        cols += [f"{foot}_ref_x_m", f"{foot}_ref_y_m", f"{foot}_ref_z_m", f"{foot}_ref_yaw_rad"]
    cols += ["base_x_m", "base_y_m", "base_z_m", "base_yaw_rad", "com_x_m", "com_y_m", "com_z_m"]
    for f in ("r", "l"):
        cols += [f"{f}foot_contact", f"{f}foot_fz_n", f"{f}cop_x_m", f"{f}cop_y_m"]
    cols += [f"target_{j}_rad" for j in cpgwalk.JOINT_NAMES]
    cols += [f"q_{j}_rad" for j in cpgwalk.JOINT_NAMES]
    return cols


def test_a_short_walk_writes_a_summary_and_a_csv(tmp_path):
    summary, trace = tmp_path / "summary.json", tmp_path / "traj.csv"
    r = run("--scenario", "a", "--vx", "0.2", "--seconds", "5", "--quiet",
            "--summary", str(summary), "--csv", str(trace))
    assert r.returncode == 0, r.stderr
    assert r.stdout == ""  # the summary went to the file
    s = json.loads(summary.read_text())
    for key in ("fell", "fall_reason", "sim_seconds", "mean_velocity", "commanded_velocity",
                "velocity_error", "distance_m", "steps_taken", "mean_step_duration_s",
                "step_duration_std_s", "early_touchdowns", "ik_failures", "scenario", "seed",
                "wall_seconds", "real_time_factor"):
        assert key in s, key
    assert s["fell"] is False and s["fall_reason"] is None
    assert s["scenario"] == "a" and s["seed"] == 0
    assert s["sim_seconds"] == pytest.approx(5.0)
    assert s["commanded_velocity"] == pytest.approx([0.2, 0.0, 0.0])
    assert 0.05 < s["mean_velocity"][0] < 0.2  # 4 s of walking, much of it the command's ramp
    assert s["velocity_error"] == pytest.approx(
        [m - c for m, c in zip(s["mean_velocity"], s["commanded_velocity"])])
    assert s["steps_taken"] >= 10 and s["real_time_factor"] > 0
    # The installed binary found the installed model, not a source tree.
    assert Path(s["settings"]["model"]).resolve() == ASSETS_DIR / "coman" / "coman.urdf"

    with trace.open(newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == expected_columns()
    assert len(rows) == 1 + 1000  # 5 s at the engine's 200 Hz
    assert all(len(row) == len(rows[0]) for row in rows)
    last = dict(zip(rows[0], rows[-1]))
    assert float(last["time_s"]) == pytest.approx(5.0)
    assert last["state"] in {"InitSingleSupport", "SingleSupport", "InitDoubleSupport", "DoubleSupport"}
    assert float(last["base_x_m"]) > 0.3
    # Written atomically: no temporary left over.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json", "traj.csv"]


def test_summary_goes_to_stdout_without_summary_flag():
    r = run("--seconds", "1.5", "--stand-seconds", "1", "--quiet")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["sim_seconds"] == pytest.approx(1.5)


def test_bad_input_exits_2_with_a_message(tmp_path):
    r = run("--vx", "0.5")
    assert r.returncode == 2 and "--vx = 0.5 m/s is outside the allowed range" in r.stderr
    bad = tmp_path / "sched.txt"
    bad.write_text("0 0.1 0 0\n1 0.1 zero 0\n")
    r = run("--schedule", str(bad))
    assert r.returncode == 2 and f"{bad}:2: vy: expected a finite number, got 'zero'" in r.stderr


def test_cpgwalk_assets_overrides_the_model_search(tmp_path):
    env = dict(os.environ, CPGWALK_ASSETS=str(tmp_path))
    r = run("--seconds", "1.5", "--quiet", env=env)
    assert r.returncode == 2 and "cannot find the COMAN model" in r.stderr and str(tmp_path) in r.stderr
    env["CPGWALK_ASSETS"] = str(ASSETS_DIR)
    r = run("--seconds", "1.5", "--stand-seconds", "0.5", "--quiet", env=env)
    assert r.returncode == 0, r.stderr


def test_the_robot_by_name_or_file_walks_as_the_default(tmp_path):
    # --robot coman, or COMAN's installed robot file, is the default walk byte for byte.
    from cpgwalk.paths import robots_dir
    walks = {}
    for label, extra in (("default", []), ("name", ["--robot", "coman"]),
                         ("file", ["--robot", str(robots_dir() / "coman.toml")])):
        csv_path, summary = tmp_path / f"{label}.csv", tmp_path / f"{label}.json"
        r = run("--vx", "0.1", "--seconds", "2", "--quiet", "--csv", str(csv_path), "--summary", str(summary),
                *extra)
        assert r.returncode == 0, r.stderr
        assert json.loads(summary.read_text())["settings"]["robot"] == "coman"
        walks[label] = csv_path.read_bytes()
    assert walks["name"] == walks["default"] and walks["file"] == walks["default"]


def test_an_unknown_robot_exits_2_naming_it_and_the_known_ones():
    r = run("--robot", "nobot", "--seconds", "1")
    assert r.returncode == 2 and "--robot: unknown robot 'nobot' (known: coman" in r.stderr, r.stderr
    env = dict(os.environ, CPGWALK_ROBOTS="/nonexistent")  # then only there: no robot at all
    r = run("--seconds", "1", env=env)
    assert r.returncode == 2 and "unknown robot 'coman' (known: none" in r.stderr, r.stderr
