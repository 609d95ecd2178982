"""`cpgwalk bench`: physics throughput per core, thread scaling, memory per world, the walk
engine alone and the whole controller loop, and the same physics measurement with PyBullet
on the project's own URDF. Figures, never assertions."""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time

from . import DEFAULT_SOLVER_ITERATIONS, DEFAULT_TIME_STEP_S, NOMINAL_POSE_RAD, World, _core, coman_urdf


def physics(seconds: float) -> dict:
    """Steps/s for standing and for joints tracking moving targets; 1 and 2 threads."""
    out = {}
    for name, moving in (("standing", False), ("moving_targets", True)):
        one = _core.bench_physics("a", coman_urdf(), seconds, moving, 1)
        two = _core.bench_physics("a", coman_urdf(), seconds, moving, 2)
        out[name] = {
            "steps_per_s_1_thread": one["steps_per_s"],
            "real_time_factor_1_thread": one["real_time_factor"],
            "steps_per_s_2_threads": two["steps_per_s"],
            "scaling_efficiency_1_to_2": two["steps_per_s"] / (2.0 * one["steps_per_s"]),
        }
    out["per_scenario_standing_steps_per_s"] = {
        s: _core.bench_physics(s, coman_urdf(), seconds / 2, False, 1)["steps_per_s"]
        for s in _core.SCENARIOS
    }
    return out


def engine_and_controller(seconds: float) -> dict:
    """The walk engine alone (ns per update, COM fits cold/warm) and WalkController.step
    (engine + 2 physics steps) on scenario a, both walking forward at 0.2 m/s."""
    # The engine alone is cheap: walk it at least 20 s (67 steps), so that the first, cold
    # fits and the command filter's ramp do not dominate the means.
    eng = _core.bench_engine(sim_seconds=max(seconds, 20.0))
    ctl = _core.bench_controller("a", coman_urdf(), seconds)
    return {"engine": eng, "controller": ctl}


def _rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def memory_per_world(scenario: str, count: int = 20) -> float:
    """Resident memory (MB) added per world, measured in a fresh interpreter."""
    code = (
        "import cpgwalk, cpgwalk.bench as b\n"
        f"w0 = cpgwalk.World({scenario!r}, 0); w0.step(10)\n"
        "r0 = b._rss_bytes()\n"
        f"ws = [cpgwalk.World({scenario!r}, i) for i in range({count})]\n"
        "[w.step(10) for w in ws]\n"
        f"print((b._rss_bytes() - r0) / {count} / 1e6)\n"
    )
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(res.stdout.strip())


class _quiet_stdout:
    """PyBullet's URDF loader prints from C: silence file descriptor 1 around it."""

    def __enter__(self):
        sys.stdout.flush()
        self._saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)

    def __exit__(self, *exc):
        os.dup2(self._saved, 1)
        os.close(self._saved)


def pybullet_steps_per_s(seconds: float, time_step_s: float, iterations: int) -> dict | None:
    """PyBullet loading our URDF, POSITION_CONTROL on the 23 joints, flat ground."""
    try:
        import pybullet as p
    except ImportError:
        return None
    cid = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        p.setTimeStep(time_step_s, physicsClientId=cid)
        p.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=cid)
        plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        p.createMultiBody(0, plane, physicsClientId=cid)
        start = World("a", 0).base_state()["position_m"]
        with _quiet_stdout():
            robot = p.loadURDF(coman_urdf(), start.tolist(), flags=p.URDF_MERGE_FIXED_LINKS,
                               physicsClientId=cid)
        index = {p.getJointInfo(robot, j, physicsClientId=cid)[1].decode(): j
                 for j in range(p.getNumJoints(robot, physicsClientId=cid))}
        joints = [index[n] for n in _core.JOINT_NAMES]
        for j, q in zip(joints, NOMINAL_POSE_RAD):
            p.resetJointState(robot, j, q, physicsClientId=cid)
        efforts = [p.getJointInfo(robot, j, physicsClientId=cid)[10] for j in joints]
        p.setJointMotorControlArray(robot, joints, p.POSITION_CONTROL,
                                    targetPositions=list(NOMINAL_POSE_RAD), forces=efforts,
                                    positionGains=[40.0 * time_step_s] * len(joints),
                                    physicsClientId=cid)
        n = int(round(seconds / time_step_s))
        t0 = time.perf_counter()
        for _ in range(n):
            p.stepSimulation(physicsClientId=cid)
        wall = time.perf_counter() - t0
        z = p.getBasePositionAndOrientation(robot, physicsClientId=cid)[0][2]
        return {"steps_per_s": n / wall, "real_time_factor": n * time_step_s / wall,
                "time_step_s": time_step_s, "solver_iterations": iterations,
                "base_height_end_m": z, "version": getattr(p, "__version__", "3.2.7")}
    finally:
        p.disconnect(cid)


def run_benchmarks(seconds: float = 20.0, with_pybullet: bool = True) -> dict:
    ours = physics(seconds)
    results = {
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                    "platform": platform.platform()},
        "settings": {"time_step_s": DEFAULT_TIME_STEP_S,
                     "solver_iterations": DEFAULT_SOLVER_ITERATIONS, "sim_seconds": seconds},
        "physics": ours,
        **engine_and_controller(seconds),
        "memory_mb_per_world": {s: memory_per_world(s) for s in _core.SCENARIOS},
    }
    if with_pybullet:
        same = pybullet_steps_per_s(seconds, DEFAULT_TIME_STEP_S, DEFAULT_SOLVER_ITERATIONS)
        usual = pybullet_steps_per_s(seconds, 1.0 / 240.0, 50)
        if same is None:
            results["pybullet"] = "not installed (pip install 'cpgwalk[bench]')"
        else:
            rtf = ours["standing"]["real_time_factor_1_thread"]
            results["pybullet"] = {
                "same_settings": same,
                "pybullet_defaults_240hz_50_iterations": usual,
                "rtf_ratio_same_settings": rtf / same["real_time_factor"],
                "rtf_ratio_vs_pybullet_defaults": rtf / usual["real_time_factor"],
            }
    return results


def format_table(r: dict) -> str:
    ph = r["physics"]
    lines = [f"time step {r['settings']['time_step_s']:.5f} s, "
             f"{r['settings']['solver_iterations']} solver iterations"]
    for k in ("standing", "moving_targets"):
        v = ph[k]
        lines.append(f"{k:15s} {v['steps_per_s_1_thread']:9.0f} steps/s/core  "
                     f"RTF {v['real_time_factor_1_thread']:6.1f}x  2 threads "
                     f"{v['steps_per_s_2_threads']:9.0f} steps/s "
                     f"({100 * v['scaling_efficiency_1_to_2']:.0f}% scaling)")
    e, c = r["engine"], r["controller"]
    lines.append(f"walk engine alone {e['ns_per_update']:9.0f} ns/update (no step start "
                 f"{e['ns_per_other_update']:.0f} ns, step start {e['ns_per_step_start_update'] / 1e3:.0f} us)")
    lines.append(f"COM fit ({e['com_harmonics']} harmonics, {e['fit_samples']} samples): cold "
                 f"{e['fit_cold_us']:.0f} us ({e['fit_cold_iterations']:.1f} LM iterations), warm "
                 f"{e['fit_warm_us']:.0f} us ({e['fit_warm_iterations']:.1f} LM iterations)")
    lines.append(f"WalkController.step (engine + {c['physics_steps'] // max(c['steps'], 1)} physics steps) "
                 f"{c['steps_per_s']:9.0f} steps/s  RTF {c['real_time_factor']:6.1f}x  "
                 f"walked {c['distance_m']:.2f} m in {c['sim_s']:.1f} s")
    for s, mb in r["memory_mb_per_world"].items():
        lines.append(f"memory per world, scenario {s}: {mb:.2f} MB")
    if isinstance(r.get("pybullet"), dict):
        pb = r["pybullet"]
        lines.append(f"PyBullet same settings: {pb['same_settings']['steps_per_s']:.0f} steps/s, "
                     f"ours/PyBullet RTF {pb['rtf_ratio_same_settings']:.1f}x")
        lines.append("PyBullet 1/240 s, 50 iterations: "
                     f"{pb['pybullet_defaults_240hz_50_iterations']['steps_per_s']:.0f} steps/s, "
                     f"ours/PyBullet RTF {pb['rtf_ratio_vs_pybullet_defaults']:.1f}x")
    else:
        lines.append(f"PyBullet: {r.get('pybullet', 'skipped')}")
    return "\n".join(lines)


if __name__ == "__main__":
    print(json.dumps(run_benchmarks(), indent=2))
