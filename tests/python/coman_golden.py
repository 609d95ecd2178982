"""COMAN's golden digests (issue 30, docs/design/icub/README.md section 4.6): sha256 of what
the robot-file refactor must leave byte-identical, recorded once and checked by every later
commit.

    python tests/python/coman_golden.py check            # compare with tests/golden/coman.json
    python tests/python/coman_golden.py record           # rewrite it (only on purpose: see below)
    python tests/python/coman_golden.py check --gait build/ctest/cpp/sim/apps/cpgwalk-gait

What is hashed:
  gait/<name>   the CSV that `cpgwalk-gait --csv` writes for the walks of the gait tests
                (cpp/sim/apps/tests/gait_tests.cmake, tests/python/test_gait_binary.py,
                tests/cpp/test_walking.cpp), each cut to WALK_SECONDS of simulated time:
                the walk's joint targets, joint angles, contacts and base path every control
                step, so the engine, the servos and Bullet all enter it.
  env/<s>       ENV_STEPS control steps of a BatchedEnv on scenario s (a-d) under seeded
                uniform actions in [-1, 1]: every step's observations, rewards, terminated
                and truncated flags, auto-resets included.
  policy        the shipped policy's deterministic actions (LoadedPolicy, the package's safe
                loader) on a fixed batch of observations drawn from a seeded generator.

A Python tool, not a C++ test, because two of the three digests are of Python-facing
outputs (the bindings' BatchedEnv and the torch policy) and the third is of the installed
binary; one file records and checks all three, and test_golden.py (beside it, importing it as a
module: it lives with the tests, not in tools/) runs the same checks.

The digests are exact, so they hold for one build configuration: g++ 12.2 (Debian
bookworm), Bullet 3.24 double precision (libbullet-dev 3.24+dfsg-2), CMake's Release
flags (-O3 -DNDEBUG; CMakeLists.txt sets no -march=native and no -ffast-math, so the code
is the same on any x86-64), numpy's PCG64 streams, and for `policy` the torch version on one
thread. Another compiler, Bullet or torch may change the last bits: then re-record on main
first (`record`), and compare branches against that. The file stores the versions it was
recorded with, and `check` names them when it fails.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import platform
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden" / "coman.json"
SCHEDULE = ROOT / "tests" / "cpp" / "data" / "gait_schedule_ok.txt"

# Shorter than the 5-minute walks of the design, to keep the check under a minute: a walk
# that drifts by one bit drifts within seconds, and 10 s hold about 30 steps each.
WALK_SECONDS = "10"
# The walks of the gait tests: forward (gait.walk_forward_10s, test_gait_binary.py), the
# same under the dt200_rows physics, the sample schedule (gait.schedule_walk), and sideways
# and turning commands as in test_walking.cpp's command grid, on uneven terrain too.
WALKS = {
    "forward_a": ["--scenario", "a", "--vx", "0.2", "--vy", "0", "--vtheta", "0"],
    "forward_a_dt200_rows": ["--scenario", "a", "--vx", "0.2", "--physics", "dt200_rows"],
    "schedule_a": ["--schedule", str(SCHEDULE)],
    "side_turn_a": ["--scenario", "a", "--vx", "0.05", "--vy", "0.05", "--vtheta", "0.2"],
    "forward_b": ["--scenario", "b", "--vx", "0.15"],
}
ENV_STEPS = 2000          # control steps per scenario, for one env
SCENARIOS = ("a", "b", "c", "d")
ENV_SEED = 7
POLICY_BATCH = 256
POLICY_SEED = 11


def gait_binary(explicit: str | None) -> str:
    exe = explicit or shutil.which("cpgwalk-gait") or shutil.which(
        "cpgwalk-gait", path=sysconfig.get_path("scripts"))
    if not exe:
        raise SystemExit("coman_golden: cpgwalk-gait not found (pip install -e . or pass --gait PATH)")
    return exe


def gait_digests(exe: str) -> dict[str, str]:
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in WALKS.items():
            csv = Path(tmp) / f"{name}.csv"
            r = subprocess.run([exe, *args, "--seconds", WALK_SECONDS, "--quiet", "--csv", str(csv),
                                "--summary", str(Path(tmp) / f"{name}.json")],
                               capture_output=True, text=True, timeout=300)
            if r.returncode != 0:
                raise SystemExit(f"coman_golden: {exe} {' '.join(args)} failed ({r.returncode}): {r.stderr}")
            out[name] = hashlib.sha256(csv.read_bytes()).hexdigest()
    return out


def env_digest(scenario: str) -> str:
    from cpgwalk import envs
    env = envs.BatchedEnv(scenario, 1, 1, ENV_SEED)
    rng = np.random.default_rng(ENV_SEED)
    h = hashlib.sha256()
    obs = env.reset(ENV_SEED)
    h.update(np.ascontiguousarray(obs).tobytes())
    for _ in range(ENV_STEPS):
        a = rng.uniform(-1.0, 1.0, (1, env.action_size)).astype(np.float32)
        r = env.step(a)
        for x in (r.observations, r.rewards, r.terminated, r.truncated):
            h.update(np.ascontiguousarray(x).tobytes())
    return h.hexdigest()


def policy_digest() -> str:
    import torch
    torch.set_num_threads(1)
    from cpgwalk.paths import SHIPPED_POLICY
    from cpgwalk.rl.policy_file import LoadedPolicy
    p = LoadedPolicy(SHIPPED_POLICY)
    rng = np.random.default_rng(POLICY_SEED)
    obs = rng.uniform(-3.0, 3.0, (POLICY_BATCH, p.obs_size)).astype(np.float32)
    return hashlib.sha256(np.ascontiguousarray(p(obs), dtype=np.float32).tobytes()).hexdigest()


def versions() -> dict[str, str]:
    import torch
    cxx = subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()
    bullet = subprocess.run(["pkg-config", "--modversion", "bullet"], capture_output=True, text=True).stdout.strip()
    return {"compiler": cxx[0] if cxx else "?", "bullet": bullet or "?", "numpy": np.__version__,
            "torch": torch.__version__, "python": platform.python_version(), "machine": platform.machine()}


def compute(gait: str | None, only: set[str] | None = None) -> dict[str, str]:
    d: dict[str, str] = {}
    if not only or "gait" in only:
        d.update({f"gait/{k}": v for k, v in gait_digests(gait_binary(gait)).items()})
    if not only or "env" in only:
        d.update({f"env/{s}": env_digest(s) for s in SCENARIOS})
    if not only or "policy" in only:
        d["policy"] = policy_digest()
    return d


def check(gait: str | None = None, only: set[str] | None = None) -> list[str]:
    """The names whose digest differs from the golden file (empty: all equal)."""
    golden = json.loads(GOLDEN.read_text())
    now = compute(gait, only)
    missing = [k for k in golden["digests"] if k.split("/")[0] in (only or {k.split("/")[0]}) and k not in now]
    return missing + [k for k, v in now.items() if golden["digests"].get(k) != v]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("action", choices=("check", "record"))
    p.add_argument("--gait", help="the cpgwalk-gait binary (default: the one on PATH)")
    p.add_argument("--only", nargs="+", choices=("gait", "env", "policy"), help="a subset of the digests")
    a = p.parse_args(argv)
    only = set(a.only) if a.only else None
    if a.action == "record":
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        old = json.loads(GOLDEN.read_text())["digests"] if only and GOLDEN.exists() else {}
        doc = {"about": "sha256 digests of COMAN's outputs: tests/python/coman_golden.py says what each is and what "
                        "it depends on. Re-record only on purpose, on main, with a reason in the commit.",
               "walk_seconds": float(WALK_SECONDS), "env_steps": ENV_STEPS, "recorded_with": versions(),
               "digests": {**old, **compute(a.gait, only)}}
        GOLDEN.write_text(json.dumps(doc, indent=2) + "\n")
        print(f"wrote {GOLDEN}")
        return 0
    bad = check(a.gait, only)
    if bad:
        rec = json.loads(GOLDEN.read_text())["recorded_with"]
        print(f"coman_golden: {len(bad)} digest(s) differ: {', '.join(bad)}\n"
              f"  recorded with {rec}\n  running with  {versions()}", file=sys.stderr)
        return 1
    print("coman_golden: all digests equal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
