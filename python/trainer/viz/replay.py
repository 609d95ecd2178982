"""Self-contained 3D replays of an episode: one HTML file with meshcat's viewer inlined
(no network needed), the robot's collision boxes, the terrain and its moving parts, the
objective marker and the pushes, and a time slider (meshcat's animation controls).

    rec = ReplayRecorder(env, scenario, seed)   # after env.reset(...)
    while ...:
        r = env.step(actions)
        rec.record(r)                           # after every step
    rec.save("episode.html")

The recorder follows one env of a `cpgwalk.envs.BatchedEnv` (`env_index`) for one
episode: it keeps a frame every 1/fps s of simulated time and stops at the end of the
episode (the env resets itself in that step, so the last frame is the one before).
The scene and the frames come from C++ (`scene_description`, `scene_frame`).
"""
from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from ..files import write_atomic

# three.js InterpolateDiscrete: the value holds until the next key.
_DISCRETE = 2300
# Arrow length (m) for a push of f newtons: 0.25 m + f / 400 N, at most 1.2 m.
_ARROW_BASE_M, _ARROW_PER_N, _ARROW_MAX_M = 0.25, 1.0 / 400.0, 1.2
# Camera: its offset from the point it follows, in three.js's y-up world (x, z up, -y):
# 1 m behind (-x), 2.4 m to the right (-y) and 1 m above the smoothed base.
_CAMERA_OFFSET = [-1.0, 1.0, 2.4]
_CAMERA_SMOOTHING_S = 0.6

_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
 body {{ margin: 0; }}
 #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
 #replay-info {{ position: absolute; left: 8px; top: 8px; padding: 4px 8px; font: 13px sans-serif;
   color: #fff; background: rgba(0, 0, 0, 0.45); border-radius: 4px; pointer-events: none; }}
 #replay-errors {{ position: absolute; left: 8px; bottom: 8px; color: #f44; font: 12px monospace;
   white-space: pre-wrap; }}
</style>
</head>
<body data-replay-status="loading">
<div id="meshcat-pane"></div>
<div id="replay-info">{info}</div>
<pre id="replay-errors"></pre>
<script>
(function () {{
  var box = document.getElementById("replay-errors");
  function note(msg) {{
    box.textContent += msg + "\\n";
    document.body.setAttribute("data-replay-errors", String(box.textContent.split("\\n").length - 1));
  }}
  window.addEventListener("error", function (e) {{ note("error: " + e.message); }});
  window.addEventListener("unhandledrejection", function (e) {{ note("rejection: " + e.reason); }});
  var consoleError = console.error;
  console.error = function () {{
    note("console.error: " + Array.prototype.join.call(arguments, " "));
    consoleError.apply(console, arguments);
  }};
}})();
</script>
<script>
{viewer_js}
</script>
<script>
var REPLAY = {meta};
var REPLAY_COMMANDS = [
{commands}
];
(function () {{
  var body = document.body;
  try {{
    var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
    window.viewer = viewer;
    for (var i = 0; i < REPLAY_COMMANDS.length; i++) {{
      var raw = atob(REPLAY_COMMANDS[i]);
      var bytes = new Uint8Array(raw.length);
      for (var k = 0; k < raw.length; k++) bytes[k] = raw.charCodeAt(k);
      viewer.handle_command_bytearray(bytes);
    }}
    var animator = viewer.animator;
    if (animator.actions.length !== REPLAY.tracked_paths) {{
      throw new Error("animation: " + animator.actions.length + " clips, expected " + REPLAY.tracked_paths);
    }}
    viewer.gui.open();
    var folders = viewer.gui.__folders;
    if (folders && folders["Scene"]) folders["Scene"].close();
    // The camera keeps its offset from a point that follows the robot (the smoothed
    // track of /replay/camera_target); orbit and zoom as usual, untick to stop following.
    var follow = {{follow_robot: true}};
    viewer.gui.add(follow, "follow_robot");
    var target = viewer.scene_tree.find(["replay", "camera_target"]).object;
    var controls = viewer.controls, camera = viewer.camera;
    var p = controls.target.clone();
    function place(first) {{
      target.updateWorldMatrix(true, false);
      target.getWorldPosition(p);
      if (first) {{
        camera.position.set(p.x + REPLAY.camera_offset[0], p.y + REPLAY.camera_offset[1],
                            p.z + REPLAY.camera_offset[2]);
      }} else {{
        camera.position.x += p.x - controls.target.x;
        camera.position.y += p.y - controls.target.y;
        camera.position.z += p.z - controls.target.z;
      }}
      controls.target.copy(p);
      controls.update();
      viewer.set_dirty();
    }}
    // replay.html#t=12.5 opens paused at 12.5 s.
    var at = /[#&]t=([0-9.]+)/.exec(window.location.hash);
    if (at) {{
      var t0 = Math.min(parseFloat(at[1]), animator.duration);
      animator.pause();
      animator.seek(t0);
      animator.display_progress(t0);
    }}
    place(true);
    function follow_step() {{
      if (follow.follow_robot) place(false);
      requestAnimationFrame(follow_step);
    }}
    requestAnimationFrame(follow_step);
    body.setAttribute("data-replay-objects", String(REPLAY.objects));
    body.setAttribute("data-replay-duration", animator.duration.toFixed(3));
    body.setAttribute("data-replay-status", "loaded");
    document.title = "loaded: " + document.title;
    var frames = 0;
    function tick() {{
      frames += 1;
      body.setAttribute("data-replay-rendered-frames", String(frames));
      if (frames < 3) requestAnimationFrame(tick);
    }}
    requestAnimationFrame(tick);
  }} catch (e) {{
    body.setAttribute("data-replay-status", "error");
    console.error("replay failed: " + (e && e.stack ? e.stack : e));
  }}
}})();
</script>
</body>
</html>
"""


def _hex_colour(rgba) -> int:
    r, g, b = (int(round(255 * float(np.clip(c, 0.0, 1.0)))) for c in rgba[:3])
    return (r << 16) | (g << 8) | b


def _quat_xyzw(m: np.ndarray) -> list:
    """Quaternion (x, y, z, w) of a rotation matrix."""
    from meshcat import transformations as tf
    q = tf.quaternion_from_matrix(m)  # w, x, y, z
    return [float(q[1]), float(q[2]), float(q[3]), float(q[0])]


def _rotation_to(direction: np.ndarray) -> np.ndarray:
    """A rotation taking +y (the axis of three.js cylinders and cones) to `direction`."""
    y = np.array([0.0, 1.0, 0.0])
    d = direction / np.linalg.norm(direction)
    v = np.cross(y, d)
    c = float(np.dot(y, d))
    if np.linalg.norm(v) < 1e-9:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k * (1.0 / (1.0 + c))


def _core_env(env: Any):
    """The `_core.BatchedEnv` behind a `cpgwalk.envs.BatchedEnv` (or that object itself)."""
    return getattr(env, "_env", env)


class ReplayRecorder:
    """Records one episode of env `env_index` of a `cpgwalk.envs.BatchedEnv` and writes it
    as a self-contained HTML replay. Create it after `env.reset(...)` (it reads the scene
    then and takes the first frame), call `record(step_result)` after every `env.step`,
    then `save(path)`.

    fps: frames kept per second of simulated time (at most one per env step).
    max_frames: when a long episode would keep more frames, every other frame is dropped
        and the rate halved (again if needed): about 1.2 kB per frame, so the default keeps
        a file under ~15 MB (25 fps for the first ~400 s of an episode, then less).
    push_hold_s: a push arrow stays visible at least this long (pushes last ~25 ms).
    label: a line shown in the page's corner (e.g. the policy).
    """

    def __init__(self, env: Any, scenario: str, seed: int, *, env_index: int = 0, fps: float = 25.0,
                 max_frames: int = 10000, push_hold_s: float = 0.3, label: str = ""):
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        if max_frames < 2:
            raise ValueError(f"max_frames must be >= 2, got {max_frames}")
        self._core = _core_env(env)
        self.env_index = int(env_index)
        self.scenario = str(scenario)
        self.seed = int(seed)
        self.fps = float(fps)
        self.max_frames = int(max_frames)
        self.frame_interval_s = 1.0 / self.fps
        self.push_hold_s = float(push_hold_s)
        self.label = str(label)
        self.scene: dict = self._core.scene_description(self.env_index)
        self.moving_nodes: list[int] = list(self.scene["moving_nodes"])
        self.times: list[float] = []
        self.poses: list[np.ndarray] = []       # [K, 7] per kept frame
        self.objectives: list[np.ndarray] = []  # (x, y, z, theta) per kept frame
        self.pushes: list[dict] = []            # start_s, end_s, force_n, point_m
        self.finished = False
        self.end_reason = ""
        self._last_time = -1.0
        self._push_count: Optional[int] = None
        self._open_push: Optional[dict] = None
        self._pending: Optional[dict] = None  # the last frame not kept
        self._keep(self._core.scene_frame(self.env_index), force=True)

    # ---- recording ---------------------------------------------------------------------

    @property
    def duration_s(self) -> float:
        return self.times[-1] if self.times else 0.0

    def record(self, step_result: Any = None) -> None:
        """Call after every env step. Stops at the end of the episode: when the step result
        says the env's episode ended (terminated or truncated), or when the world's clock
        went back (the env was reset)."""
        if self.finished:
            return
        i = self.env_index
        if step_result is not None and (bool(step_result.terminated[i]) or bool(step_result.truncated[i])):
            self._finish("terminated" if bool(step_result.terminated[i]) else "truncated")
            return
        frame = self._core.scene_frame(i)
        if frame["time_s"] + 1e-9 < self._last_time:
            self._finish("reset")
            return
        self._track_push(frame)
        self._keep(frame)

    def _finish(self, reason: str) -> None:
        self.finished = True
        self.end_reason = reason
        self._open_push = None
        if self._pending is not None:  # the episode ends on its last frame
            self._keep(self._pending, force=True)
            self._pending = None

    def _keep(self, frame: dict, force: bool = False) -> None:
        t = float(frame["time_s"])
        self._last_time = t
        if self._push_count is None:
            self._push_count = int(frame["push_count"])
        if not force and self.times and t < self.times[-1] + self.frame_interval_s - 1e-6:
            self._pending = frame
            return
        self._pending = None
        self.times.append(t)
        self.poses.append(np.asarray(frame["poses"], dtype=np.float32).copy())
        obj = frame.get("objective")
        self.objectives.append(np.asarray(obj if obj is not None else (np.nan,) * 4, dtype=np.float64))
        if len(self.times) > self.max_frames:  # halve the rate, keeping the first and last frames
            keep = list(range(0, len(self.times) - 1, 2)) + [len(self.times) - 1]
            self.times = [self.times[k] for k in keep]
            self.poses = [self.poses[k] for k in keep]
            self.objectives = [self.objectives[k] for k in keep]
            self.frame_interval_s *= 2

    def _track_push(self, frame: dict) -> None:
        t = float(frame["time_s"])
        count = int(frame["push_count"])
        started = self._push_count is not None and count != self._push_count
        self._push_count = count
        active = bool(frame["push_active"])
        if started or (active and self._open_push is None):
            # Started during this step: it is shown from the step's start.
            start = max(0.0, self._last_time) if started else t
            self._open_push = {"start_s": start, "end_s": t,
                               "force_n": np.asarray(frame["push_force_n"], dtype=np.float64).copy(),
                               "point_m": np.asarray(frame["push_point_m"], dtype=np.float64).copy()}
            self.pushes.append(self._open_push)
        if self._open_push is not None:
            if active:
                self._open_push["end_s"] = t
            else:
                self._open_push = None

    # ---- writing -----------------------------------------------------------------------

    def save(self, path: Union[str, Path]) -> Path:
        """Writes the replay as one HTML file (meshcat's viewer inlined) and returns its path."""
        path = Path(path)
        commands, meta = self._commands()
        js = (Path(_meshcat_viewer_dir()) / "dist" / "main.min.js").read_text(encoding="utf-8")
        if "</script" in js.lower():  # would end the inline script early
            js = js.replace("</script", "<\\/script").replace("</SCRIPT", "<\\/SCRIPT")
        title = f"cpgwalk replay: scenario {self.scenario}, seed {self.seed}"
        info = f"cpgwalk replay &middot; scenario {html.escape(self.scenario)} &middot; seed {self.seed}"
        info += f" &middot; {self.duration_s:.1f} s &middot; {len(self.times)} frames"
        if self.end_reason:
            info += f" &middot; ended: {html.escape(self.end_reason)}"
        if self.label:
            info += f" &middot; {html.escape(self.label)}"
        page = _PAGE.format(title=html.escape(title), info=info, viewer_js=js, meta=json.dumps(meta),
                            commands=",\n".join(f'"{c}"' for c in commands))
        path.parent.mkdir(parents=True, exist_ok=True)
        return write_atomic(path, page)

    def _commands(self) -> tuple[list[str], dict]:
        """meshcat commands (msgpack, base64) for the scene, then one set_animation."""
        import umsgpack
        from meshcat import geometry as g
        from meshcat.commands import SetObject, SetProperty, SetTransform
        from meshcat.path import Path as MPath

        out: list[str] = []

        def send(cmd) -> None:
            out.append(base64.b64encode(umsgpack.packb(cmd.lower())).decode("ascii"))

        def p(*parts: str) -> MPath:
            entries: tuple = ()
            for part in parts:
                entries += tuple(x for x in part.split("/") if x)
            return MPath(entries)

        def material(rgba, **kw) -> Any:
            opacity = float(rgba[3])
            return g.MeshLambertMaterial(color=_hex_colour(rgba), opacity=opacity,
                                         transparent=opacity < 1.0, **kw)

        send(SetProperty("visible", False, p("Grid")))
        send(SetProperty("visible", False, p("Axes")))

        nodes = self.scene["nodes"]
        n_objects = 0
        for node in nodes:
            send(SetTransform(np.asarray(node["pose"], dtype=np.float64), p("replay", node["name"])))
        for shape in self.scene["shapes"]:
            node = nodes[int(shape["node"])]
            geom, local = self._geometry(shape, g)
            if geom is None:
                continue
            extra = {"depthWrite": False} if node["role"] == "water" else {}
            vc = shape["type"] == "heightfield"
            mat = material(np.asarray(shape["colour"]), vertexColors=vc, **extra)
            path = p("replay", shape["id"])
            send(SetObject(geom, mat, path))
            send(SetTransform(np.asarray(shape["pose_in_node"], dtype=np.float64) @ local, path))
            n_objects += 1

        # The objective: a disc of the conquer radius, a pole and a heading bar.
        up = np.eye(4)
        up[:3, :3] = _rotation_to(np.array([0.0, 0.0, 1.0]))
        for name, geom, rgba, pose in (
                ("disc", g.Cylinder(0.01, 0.15), (1.0, 0.85, 0.1, 0.8), up @ _translation(0, 0.005, 0)),
                ("pole", g.Cylinder(0.6, 0.012), (1.0, 0.85, 0.1, 1.0), up @ _translation(0, 0.3, 0)),
                ("heading", g.Box([0.3, 0.03, 0.012]), (0.95, 0.3, 0.1, 1.0), _translation(0.15, 0, 0.012))):
            path = p("replay", "objective", name)
            send(SetObject(geom, material(rgba), path))
            send(SetTransform(pose, path))
            n_objects += 1

        # The push arrow, along +y of its node from the tail (y = -1) to the tip (y = 0);
        # the node is scaled along y to the arrow's length and placed with its tip at the
        # pushed point.
        for name, geom, pose in (("shaft", g.Cylinder(0.8, 0.03), _translation(0, -0.6, 0)),
                                 ("head", g.Cylinder(0.2, radiusTop=0.0, radiusBottom=0.07), _translation(0, -0.1, 0))):
            path = p("replay", "push", name)
            send(SetObject(geom, material((0.95, 0.1, 0.55, 1.0)), path))
            send(SetTransform(pose, path))
            n_objects += 1
        send(SetProperty("visible", False, p("replay", "push")))

        animations = self._animations(p)
        out.append(base64.b64encode(umsgpack.packb({
            "type": "set_animation", "path": "",
            "animations": animations,
            "options": {"play": True, "repetitions": 1},
        })).decode("ascii"))
        meta = {"scenario": self.scenario, "seed": self.seed, "frames": len(self.times),
                "duration_s": self.duration_s, "objects": n_objects, "tracked_paths": len(animations),
                "pushes": len(self.pushes), "camera_offset": _CAMERA_OFFSET}
        return out, meta

    @staticmethod
    def _geometry(shape: dict, g) -> tuple[Any, np.ndarray]:
        """meshcat geometry of a scene shape, and its pose in the shape frame."""
        h = np.asarray(shape["half_extents"], dtype=np.float64)
        kind = shape["type"]
        local = np.eye(4)
        if kind == "box":
            return g.Box((2 * h).tolist()), local
        if kind == "sphere":
            return g.Sphere(float(h[0])), local
        if kind in ("cylinder", "capsule"):  # a capsule is drawn as a cylinder over its length
            length = 2 * float(h[2]) + (2 * float(h[0]) if kind == "capsule" else 0.0)
            local[:3, :3] = _rotation_to(np.array([0.0, 0.0, 1.0]))
            return g.Cylinder(length, float(h[0])), local
        if kind == "plane":  # a thin slab whose top is the plane
            return g.Box([2 * float(h[0]), 2 * float(h[1]), 0.02]), _translation(0, 0, -0.01)
        if kind == "heightfield":
            v = np.asarray(shape["vertices"], dtype=np.float32)
            z = v[:, 2]
            span = max(float(z.max() - z.min()), 1e-6)
            shade = 0.8 + 0.35 * (z - z.min()) / span  # brighter where higher: bumps show
            base = np.asarray(shape["colour"], dtype=np.float32)[:3]
            colours = np.clip(shade[:, None] * base[None, :], 0.0, 1.0)
            return g.TriangularMeshGeometry(v, np.asarray(shape["triangles"], dtype=np.uint32), colours), local
        return None, local

    def _animations(self, p) -> list[dict]:
        import umsgpack

        times = np.asarray(self.times, dtype=np.float32)

        def f32(a) -> Any:
            return umsgpack.Ext(0x17, np.ascontiguousarray(a, dtype=np.float32).tobytes())

        def track(name: str, jstype: str, t, values, discrete: bool = False) -> dict:
            tr = {"name": "." + name, "type": jstype, "times": f32(t),
                  "values": f32(values) if jstype != "boolean" else [bool(x) for x in values]}
            if discrete:
                tr["interpolation"] = _DISCRETE
            return tr

        def clip(path, tracks: list[dict]) -> dict:
            return {"path": path.lower(), "clip": {"fps": 1, "name": "default", "tracks": tracks}}

        anims = []
        nodes = self.scene["nodes"]
        poses = np.stack(self.poses) if self.poses else np.zeros((0, len(self.moving_nodes), 7))
        for k, n in enumerate(self.moving_nodes):
            node_path = p("replay", nodes[n]["name"])
            anims.append(clip(node_path, [track("position", "vector3", times, poses[:, k, :3]),
                                          track("quaternion", "quaternion", times, poses[:, k, 3:])]))

        obj = np.stack(self.objectives)
        if np.isfinite(obj).all():
            quats = np.zeros((len(obj), 4))
            quats[:, 2] = np.sin(obj[:, 3] / 2)
            quats[:, 3] = np.cos(obj[:, 3] / 2)
            anims.append(clip(p("replay", "objective"),
                              [track("position", "vector3", times, obj[:, :3]),
                               track("quaternion", "quaternion", times, quats)]))

        # The camera's centre of attention follows the base, smoothed.
        base = next((k for k, n in enumerate(self.moving_nodes) if nodes[n]["role"] == "robot"), None)
        if base is not None and len(times):
            target = poses[:, base, :3].copy()
            for j in range(1, len(target)):
                a = min(1.0, float(times[j] - times[j - 1]) / _CAMERA_SMOOTHING_S)
                target[j] = target[j - 1] + a * (target[j] - target[j - 1])
            target[:, 2] -= 0.2
            anims.append(clip(p("replay", "camera_target"), [track("position", "vector3", times, target)]))

        if self.pushes:
            t, vis, pos, quat, scale = [0.0], [False], [[0, 0, 0]], [[0, 0, 0, 1]], [[1, 1, 1]]
            for push in self.pushes:
                f = push["force_n"]
                mag = float(np.linalg.norm(f))
                if mag <= 0:
                    continue
                m = np.eye(4)
                m[:3, :3] = _rotation_to(f)
                start, end = push["start_s"], max(push["end_s"], push["start_s"] + self.push_hold_s)
                length = min(_ARROW_MAX_M, _ARROW_BASE_M + _ARROW_PER_N * mag)
                if start <= t[-1]:  # overlaps the previous arrow: follows it
                    start = t[-1] + 1e-3
                end = max(end, start + 1e-3)
                t += [start, end]
                vis += [True, False]
                pos += [push["point_m"].tolist()] * 2
                quat += [_quat_xyzw(m)] * 2
                scale += [[1.0, length, 1.0]] * 2
            tt = np.asarray(t)
            anims.append(clip(p("replay", "push"), [
                track("visible", "boolean", tt, vis),
                track("position", "vector3", tt, np.asarray(pos), discrete=True),
                track("quaternion", "quaternion", tt, np.asarray(quat), discrete=True),
                track("scale", "vector3", tt, np.asarray(scale), discrete=True)]))
        return anims


def _translation(x: float, y: float, z: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def _meshcat_viewer_dir() -> str:
    import meshcat
    return meshcat.viewer_assets_path()
