"""HTML replays: the scene snapshots from C++ (shapes, moving parts, frames), the
self-contained file the recorder writes (decoded back into meshcat commands), its size,
the play command, and the page opened in headless Chromium (loads, animates, no errors)."""
import base64
import json
import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

from cpgwalk.envs import BaselinePolicy, BatchedEnv

pytest.importorskip("meshcat")
umsgpack = pytest.importorskip("umsgpack")

from cpgwalk.viz.replay import ReplayRecorder  # noqa: E402


def run_episode(scenario, seconds, seed=0, **kwargs):
    env = BatchedEnv(scenario, 1, 1, seed, max_episode_s=float(seconds), **kwargs)
    obs = env.reset(seed)
    rec = ReplayRecorder(env, scenario, seed, label="test")
    policy = BaselinePolicy()
    steps = 0
    while True:
        r = env.step(policy(obs))
        steps += 1
        rec.record(r)
        if r.terminated[0] or r.truncated[0]:
            return env, rec, r, steps
        obs = r.observations


def roles(scene):
    out = {}
    for n in scene["nodes"]:
        out[n["role"]] = out.get(n["role"], 0) + 1
    return out


def decode(path):
    """The page's metadata and its meshcat commands, unpacked as the viewer gets them."""
    text = path.read_text(encoding="utf-8")
    meta = json.loads(re.search(r"var REPLAY = (\{.*?\});\n", text).group(1))
    block = re.search(r"var REPLAY_COMMANDS = \[\n(.*?)\n\];", text, re.S).group(1)
    cmds = [umsgpack.unpackb(base64.b64decode(s.strip().strip('"'))) for s in block.split(",\n")]
    return text, meta, cmds


# ---- the C++ scene snapshots ------------------------------------------------------------

@pytest.mark.parametrize("scenario, expected", [
    ("a", {"robot": 24, "ground": 1}),
    ("b", {"robot": 24, "ground": 2}),
    ("c", {"robot": 24, "ground": 1, "platform": 1}),
    ("d", {"robot": 24, "ground": 3, "seesaw": 3, "water": 1}),
])
def test_scene_description_lists_robot_and_terrain(scenario, expected):
    env = BatchedEnv(scenario, 1, 1, 0)
    env.reset(0)
    scene = env._env.scene_description(0)
    assert scene["scenario"] == scenario
    assert roles(scene) == expected
    names = [n["name"] for n in scene["nodes"]]
    assert len(set(names)) == len(names) and len({s["id"] for s in scene["shapes"]}) == len(scene["shapes"])
    moving = [i for i, n in enumerate(scene["nodes"]) if n["moving"]]
    assert scene["moving_nodes"] == moving
    assert all(scene["nodes"][i]["role"] in ("robot", "platform", "seesaw") for i in moving)
    robot_shapes = [s for s in scene["shapes"] if scene["nodes"][s["node"]]["role"] == "robot"]
    assert len(robot_shapes) == 34 and all(s["type"] == "box" for s in robot_shapes)
    feet = [s for s in robot_shapes if s["id"].startswith(("robot/RFoot/", "robot/LFoot/"))]
    assert len(feet) == 2
    for s in feet:  # the 0.2 x 0.1 x 0.04 m foot boxes
        np.testing.assert_allclose(sorted(2 * s["half_extents"]), [0.04, 0.1, 0.2], atol=1e-9)
    frame = env._env.scene_frame(0)
    assert frame["poses"].shape == (len(moving), 7) and frame["time_s"] == 0.0
    np.testing.assert_allclose(np.linalg.norm(frame["poses"][:, 3:], axis=1), 1.0, atol=1e-9)
    base = frame["poses"][0]  # the first moving node is the base (Waist)
    assert scene["nodes"][moving[0]]["name"] == "robot/Waist"
    np.testing.assert_allclose(base[:2], env.robot_xy_yaw(0)[:2], atol=1e-9)
    np.testing.assert_allclose(frame["objective"][[0, 1, 3]], env.objective(0), atol=1e-12)


def test_heightfield_meshes_match_the_terrain():
    env = BatchedEnv("b", 1, 1, 3)
    env.reset(3)
    scene = env._env.scene_description(0)
    (hf,) = [s for s in scene["shapes"] if s["type"] == "heightfield"]
    assert (hf["nx"], hf["ny"]) == (81, 81)
    pose = scene["nodes"][hf["node"]]["pose"]
    v = hf["vertices"].astype(np.float64) @ pose[:3, :3].T + pose[:3, 3]
    grid = v.reshape(81, 81, 3)
    np.testing.assert_allclose(grid[0, :, 0], np.linspace(-10, 10, 81), atol=1e-5)  # x along a row
    np.testing.assert_allclose(grid[:, 0, 1], np.linspace(-10, 10, 81), atol=1e-5)  # y down the rows
    assert v[:, 2].min() >= -1e-6 and v[:, 2].max() <= 0.02 + 1e-6 and v[:, 2].std() > 0.003
    centre = grid[40, 40]  # the level start pad
    assert abs(centre[2] - 0.01) < 1e-6
    t = hf["triangles"]
    assert t.shape == (2 * 80 * 80, 3) and t.min() == 0 and t.max() == 81 * 81 - 1
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    assert (np.cross(b - a, c - a)[:, 2] > 0).all()  # counter-clockwise seen from above
    # Islands: two grids over x in [1.5, 6] and [-6, -1.5], y in [-2.5, 2.5], rising outwards.
    env = BatchedEnv("d", 1, 1, 0)
    env.reset(0)
    scene = env._env.scene_description(0)
    for hf in (s for s in scene["shapes"] if s["type"] == "heightfield"):
        pose = scene["nodes"][hf["node"]]["pose"]
        v = hf["vertices"].astype(np.float64) @ pose[:3, :3].T + pose[:3, 3]
        assert (hf["nx"], hf["ny"]) == (19, 21)
        np.testing.assert_allclose(sorted(np.abs([v[:, 0].min(), v[:, 0].max()])), [1.5, 6.0], atol=1e-5)
        np.testing.assert_allclose([v[:, 1].min(), v[:, 1].max()], [-2.5, 2.5], atol=1e-5)
        inner = v[np.abs(np.abs(v[:, 0]) - 1.5) < 1e-3, 2]
        outer = v[np.abs(np.abs(v[:, 0]) - 6.0) < 1e-3, 2]
        assert outer.mean() - inner.mean() > 0.2  # 3 deg over 4.5 m: 0.24 m


def test_frames_follow_the_platform_and_the_robot():
    env = BatchedEnv("c", 1, 1, 0, max_episode_s=10.0)
    obs = env.reset(0)
    scene = env._env.scene_description(0)
    k = [scene["nodes"][i]["role"] for i in scene["moving_nodes"]].index("platform")
    first = env._env.scene_frame(0)
    for _ in range(100):  # 2 s
        obs = env.step(BaselinePolicy()(obs)).observations
    later = env._env.scene_frame(0)
    assert abs(later["time_s"] - 2.0) < 1e-6
    q0, q1 = first["poses"][k, 3:], later["poses"][k, 3:]
    assert abs(abs(float(np.dot(q0, q1))) - 1.0) > 1e-6  # the platform tilted
    np.testing.assert_allclose(later["poses"][0, :2], env.robot_xy_yaw(0)[:2], atol=1e-9)


def test_pushes_are_readable():
    env = BatchedEnv("a", 1, 1, 0, push_force_n=80.0, push_interval_s=0.5, push_duration_s=0.1)
    obs = env.reset(0)
    seen = []
    for _ in range(40):
        obs = env.step(BaselinePolicy()(obs)).observations
        f = env._env.scene_frame(0)
        seen.append((f["push_count"], f["push_active"], np.linalg.norm(f["push_force_n"])))
    assert seen[0][0] == 0 and seen[-1][0] >= 1
    assert any(active for _, active, _ in seen)
    assert all(abs(n - 80.0) < 1e-9 for c, _, n in seen if c > 0)


# ---- the recorder and the file ----------------------------------------------------------

@pytest.mark.parametrize("scenario", ["c", "d"])
def test_replay_file_is_self_contained_and_holds_the_scene(tmp_path, scenario):
    env, rec, r, steps = run_episode(scenario, 3.0, push_force_n=60.0, push_interval_s=1.0)
    assert rec.finished and rec.end_reason in ("truncated", "terminated")
    times = np.array(rec.times)
    assert times[0] == 0.0 and (np.diff(times)[:-1] > 0.039).all()  # 25 per s, then the last one
    assert len(times) >= int(0.9 * 25 * times[-1])
    assert rec.pushes and all(np.linalg.norm(p["force_n"]) == pytest.approx(60.0) for p in rec.pushes)
    out = rec.save(tmp_path / f"replay_{scenario}.html")
    text, meta, cmds = decode(out)
    # Self-contained: the viewer is inline and nothing is fetched.
    assert "MeshCat" in text and "<script src" not in text.lower()
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text, re.I)
    assert "fetch(" not in text.split("var REPLAY =")[1]
    assert meta["scenario"] == scenario and meta["frames"] == len(rec.times)
    objects = {c["path"]: c["object"] for c in cmds if c["type"] == "set_object"}
    assert len(objects) == meta["objects"]
    paths = set(objects)
    assert {"/replay/robot/Waist/0", "/replay/robot/RFoot/0", "/replay/robot/LFoot/0"} <= paths
    assert sum(p.startswith("/replay/robot/") for p in paths) == 34
    assert {"/replay/objective/disc", "/replay/objective/pole", "/replay/push/shaft"} <= paths
    terrain = {p.split("/")[3].rsplit("_", 1)[0] for p in paths if p.startswith("/replay/terrain/")}
    assert terrain == ({"ground", "platform"} if scenario == "c" else {"ground", "seesaw", "water"})
    if scenario == "d":
        meshes = [o for p, o in objects.items() if "ground" in p and o["geometries"][0]["type"] == "BufferGeometry"]
        assert len(meshes) == 2  # the islands' heightfields, as triangle meshes
    (anim,) = [c for c in cmds if c["type"] == "set_animation"]
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    assert len(clips) == meta["tracked_paths"]
    moving = {p for p in clips if p.startswith("/replay/terrain/")}
    assert moving == ({"/replay/terrain/platform_1"} if scenario == "c"
                      else {"/replay/terrain/seesaw_2", "/replay/terrain/seesaw_3", "/replay/terrain/seesaw_4"})
    assert {"/replay/robot/Waist", "/replay/objective", "/replay/push", "/replay/camera_target"} <= set(clips)
    waist = {t["name"]: t for t in clips["/replay/robot/Waist"]["tracks"]}
    t = np.frombuffer(waist[".position"]["times"].data, dtype=np.float32)
    xyz = np.frombuffer(waist[".position"]["values"].data, dtype=np.float32).reshape(-1, 3)
    np.testing.assert_allclose(t, times, atol=1e-6)
    np.testing.assert_allclose(xyz, np.stack(rec.poses)[:, 0, :3], atol=1e-6)
    push = {t["name"]: t for t in clips["/replay/push"]["tracks"]}
    assert push[".visible"]["values"][0] is False and True in push[".visible"]["values"]


def test_objective_marker_moves_to_each_new_objective(tmp_path):
    env = BatchedEnv("a", 1, 1, 0, max_episode_s=3.0)
    obs = env.reset(0)
    rec = ReplayRecorder(env, "a", 0)
    for _ in range(50):
        obs = env.step(BaselinePolicy()(obs)).observations
        rec.record()
    first = rec.objectives[0].copy()
    env._env.reset(None)  # a new episode draws a new objective; the clock restarts
    rec.record()
    assert rec.finished and rec.end_reason == "reset"
    rec2 = ReplayRecorder(env, "a", 0)
    assert not np.allclose(rec2.objectives[0][:2], first[:2])


def test_long_episodes_are_thinned_not_truncated():
    env = BatchedEnv("a", 1, 1, 0, max_episode_s=20.0)
    obs = env.reset(0)
    rec = ReplayRecorder(env, "a", 0, max_frames=100)
    while not rec.finished:
        r = env.step(BaselinePolicy()(obs))
        rec.record(r)
        obs = r.observations
    assert len(rec.times) <= 100 and rec.times[-1] > 19.9 and rec.frame_interval_s == pytest.approx(0.04 * 8)


def test_size_stays_small(tmp_path):
    import meshcat
    from pathlib import Path
    _, rec, _, _ = run_episode("a", 10.0)
    assert rec.end_reason == "truncated"
    size = rec.save(tmp_path / "a.html").stat().st_size
    viewer = (Path(meshcat.viewer_assets_path()) / "dist" / "main.min.js").stat().st_size
    per_s = (size - viewer) / rec.duration_s  # scene and frames: ~30 kB per s at 25 fps
    assert size < 4e6 and viewer + 30 * per_s < 15e6, (size, per_s)


@pytest.mark.slow
def test_play_command_writes_a_replay(tmp_path):
    out = tmp_path / "out.html"
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "play", "--policy", "baseline", "--scenario", "d",
                        "--seconds", "10", "--replay", str(out), "--json"], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["replay"] == str(out)
    _, meta, _ = decode(out)
    assert meta["scenario"] == "d" and meta["frames"] > 1 and out.stat().st_size < 15e6


# ---- in a browser -----------------------------------------------------------------------

def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        exe = shutil.which(name)
        if exe:
            return exe
    pytest.skip("no Chromium installed (scripts/setup.sh --test installs Debian's chromium)")


def open_in_chromium(page, tmp_path, hash_=""):
    """The page's DOM after it loaded and ran ~3 s of (virtual) time, and Chromium's log."""
    profile = tmp_path / f"profile-{os.getpid()}"
    cmd = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
           "--enable-unsafe-swiftshader", "--disable-extensions", "--no-first-run", "--disable-dev-shm-usage",
           f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
           "--virtual-time-budget=3000", "--dump-dom", page.resolve().as_uri() + hash_]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr[-3000:]
    return r.stdout, r.stderr


def page_state(dom):
    body = re.search(r"<body([^>]*)>", dom).group(1)
    attrs = dict(re.findall(r'([\w-]+)="([^"]*)"', body))
    errors = re.search(r'<pre id="replay-errors">(.*?)</pre>', dom, re.S).group(1)
    return attrs, errors


@pytest.mark.parametrize("scenario", ["c", "d"])
@pytest.mark.slow
def test_replay_loads_in_headless_chromium(tmp_path, scenario):
    chromium()
    _, rec, _, _ = run_episode(scenario, 2.0, push_force_n=60.0, push_interval_s=1.0)
    out = rec.save(tmp_path / f"replay_{scenario}.html")
    _, meta, _ = decode(out)
    dom, log = open_in_chromium(out, tmp_path)
    attrs, errors = page_state(dom)
    assert attrs.get("data-replay-status") == "loaded", (attrs, errors, log[-3000:])
    assert errors.strip() == "" and "data-replay-errors" not in attrs, errors
    assert "Uncaught" not in log, log[-3000:]
    assert int(attrs["data-replay-objects"]) == meta["objects"]
    assert float(attrs["data-replay-duration"]) == pytest.approx(rec.duration_s, abs=1e-3)
    assert int(attrs["data-replay-rendered-frames"]) >= 1
    # Opened at a moment: paused there, still without errors.
    dom, _ = open_in_chromium(out, tmp_path, "#t=1.5")
    attrs, errors = page_state(dom)
    assert attrs.get("data-replay-status") == "loaded" and errors.strip() == "", errors


@pytest.mark.slow
def test_a_broken_replay_is_reported_by_the_browser_check(tmp_path):
    chromium()
    _, rec, _, _ = run_episode("a", 1.0)
    out = rec.save(tmp_path / "good.html")
    text = out.read_text(encoding="utf-8")
    bad = tmp_path / "bad.html"
    # Negative control: a command that is not msgpack (0xc1 is never used) must be reported.
    bad.write_text(text.replace("var REPLAY_COMMANDS = [\n", 'var REPLAY_COMMANDS = [\n"wQ==",\n', 1),
                   encoding="utf-8")
    dom, _ = open_in_chromium(bad, tmp_path)
    attrs, errors = page_state(dom)
    assert attrs.get("data-replay-status") == "error" and "replay failed" in errors
