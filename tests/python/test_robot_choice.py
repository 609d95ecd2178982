"""The env takes its robot by name or robot file (robots.py): an unknown one is refused
before any world is built, naming it and the known robots; COMAN by name, by its file or by
default steps alike; each robot's Gymnasium ids come from its file's gym_name."""
import numpy as np
import pytest

from cpgwalk import envs, robots
from cpgwalk.envs import registry
from cpgwalk.paths import robots_dir


def other_robot(tmp_path, name="testbot", gym_name="Testbot"):
    """COMAN's robot file under another name (its URDF path made absolute): a second robot
    the package does not ship."""
    coman = robots.robot("coman")
    text = (robots_dir() / "coman.toml").read_text()
    for old, new in (('name = "coman"', f'name = "{name}"'), ('gym_name = "Coman"', f'gym_name = "{gym_name}"'),
                     ('path = "../assets/coman/coman.urdf"', f'path = "{coman.urdf_path}"')):
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_a_robot_is_a_name_or_a_robot_file(tmp_path):
    assert robots.robot("coman") == robots.robot(str(robots_dir() / "coman.toml"))
    assert robots.robot("coman").name == "coman" and robots.robot("coman").gym_name == "Coman"
    bot = robots.robot(str(other_robot(tmp_path)))
    assert (bot.name, bot.gym_name) == ("testbot", "Testbot")


@pytest.mark.parametrize("value", ["nobot", "robots/nothere.toml", ""])
def test_an_unknown_robot_is_refused_naming_it(value):
    with pytest.raises(ValueError) as e:
        envs.BatchedEnv("a", 1, 1, 0, robot=value)
    message = str(e.value)
    assert f"robot {value!r}" in message or f"robot '{value}'" in message
    if value == "nobot":
        assert "known: coman" in message


def test_a_file_that_is_no_robot_file_names_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "bad"\n')
    with pytest.raises(ValueError, match="bad.toml"):
        envs.BatchedEnv("a", 1, 1, 0, robot=str(bad))


def test_coman_by_name_by_file_and_by_default_steps_alike(tmp_path):
    made = [envs.BatchedEnv("b", 1, 1, 3), envs.BatchedEnv("b", 1, 1, 3, robot="coman"),
            envs.BatchedEnv("b", 1, 1, 3, robot=str(robots_dir() / "coman.toml")),
            envs.BatchedEnv("b", 1, 1, 3, robot=str(other_robot(tmp_path)))]
    assert [e.robot.name for e in made] == ["coman", "coman", "coman", "testbot"]
    first = [e.reset(3) for e in made]
    for o in first[1:]:
        np.testing.assert_array_equal(o, first[0])
    rng = np.random.default_rng(0)
    for _ in range(40):
        a = rng.uniform(-1, 1, (1, envs.ACTION_SIZE)).astype(np.float32)
        steps = [e.step(a) for e in made]
        for s in steps[1:]:
            np.testing.assert_array_equal(s.observations, steps[0].observations)
            np.testing.assert_array_equal(s.rewards, steps[0].rewards)


def test_comans_gym_ids_are_unchanged_and_each_robot_gets_its_own(tmp_path):
    gymnasium = pytest.importorskip("gymnasium")
    assert registry.ENV_IDS == {"a": "cpgwalk/Coman-Flat-v0", "b": "cpgwalk/Coman-Uneven-v0",
                                "c": "cpgwalk/Coman-Tilting-v0", "d": "cpgwalk/Coman-Islands-v0"}
    path = str(other_robot(tmp_path, "gymbot", "Gymbot"))
    assert registry.env_ids(path)["a"] == "cpgwalk/Gymbot-Flat-v0"
    registry.register_gymnasium_ids([path])
    spec = gymnasium.spec("cpgwalk/Gymbot-Uneven-v0")
    assert spec.kwargs == {"scenario": "b", "robot": path}
    env = gymnasium.make("cpgwalk/Gymbot-Flat-v0")
    assert env.unwrapped._env.robot.name == "gymbot"
    env.close()
