"""The `dt200_pruned` preset tests only the collision pairs that can matter (issue 27):
read from Bullet's own dispatcher by the collision census, against `dt200_rows` on the
same seeds. The physical proofs of the preset are ctest's PhysicsProofs.dt200_pruned."""
import pytest

from cpgwalk import _core
from cpgwalk.paths import coman_urdf

LEGS = ("HipMot", "ThighUpLeg", "ThighLowLeg", "LowLeg", "Footmot", "Foot")
BELOW_KNEE = ("LowLeg", "Footmot", "Foot")


def _census(scenario: str, preset: str) -> dict:
    # 4 s of the baseline with small random residuals: enough steps for every pair the
    # broadphase holds to be seen many times.
    return _core.collision_census(scenario, coman_urdf(), 4.0, 3, 0.1, 0.0, 0.0, preset)


def _pairs(r: dict) -> dict:
    return {(t["a"], t["b"]): t for t in r["pairs"] if t["tested"]}


def _leg_link(name: str) -> str | None:
    """'LowLeg' of 'RLowLeg', None for a body that is not a leg's."""
    if name[:1] in "LR" and name[1:] in LEGS:
        return name[1:]
    return None


@pytest.mark.parametrize("scenario", ["a", "b", "c", "d"])
def test_only_the_shanks_and_feet_self_collide(scenario):
    full, pruned = _pairs(_census(scenario, "dt200_rows")), _pairs(_census(scenario, "dt200_pruned"))
    self_full = {p for p in full if _leg_link(p[0]) and _leg_link(p[1])}
    self_pruned = {p for p in pruned if _leg_link(p[0]) and _leg_link(p[1])}
    assert self_pruned, "the legs no longer meet at all"
    assert all(_leg_link(a) in BELOW_KNEE and _leg_link(b) in BELOW_KNEE for a, b in self_pruned)
    assert any(_leg_link(a) not in BELOW_KNEE for a, _ in self_full), "dt200_rows tests the thighs"
    assert self_pruned < self_full


@pytest.mark.parametrize("scenario,floor_kept", [("a", True), ("b", False), ("c", True), ("d", False)])
def test_the_floor_under_a_terrain_is_not_tested_against_the_robot(scenario, floor_kept):
    full_run, pruned_run = _census(scenario, "dt200_rows"), _census(scenario, "dt200_pruned")
    full, pruned = _pairs(full_run), _pairs(pruned_run)
    plane = lambda pairs: {p for p in pairs if "STATICPLANE" in p[1]}  # noqa: E731
    assert len(plane(full)) >= 20  # a plane's box is infinite: every link, every step
    assert bool(plane(pruned)) == floor_kept
    # What the feet stand on is tested as before, and nothing is tested that was not.
    feet = {p for p in full if p[0] in ("RFoot", "LFoot") and p[1].startswith("terrain/")
            and "STATICPLANE" not in p[1]}
    assert feet <= set(pruned)
    assert set(pruned) <= set(full)
    tests_per_step = lambda r: sum(t["tested"] for t in r["pairs"]) / r["control_steps"]  # noqa: E731
    assert tests_per_step(pruned_run) < 0.75 * tests_per_step(full_run)
