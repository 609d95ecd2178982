"""Robots by name: the package finds a robot's file from its name, and an unknown name
is an error naming it and the robots it knows."""
import tomllib

import pytest

from cpgwalk import paths


def test_coman_is_found_by_name_and_is_the_installed_robot_file():
    path = paths.robot_file("coman")
    assert path == paths.robots_dir() / "coman.toml"
    with open(path, "rb") as f:
        assert tomllib.load(f)["name"] == "coman"
    assert "coman" in paths.robot_names()


@pytest.mark.parametrize("name", ["nobot", "../robots/coman", ""])
def test_an_unknown_robot_names_itself_and_the_known_ones(name):
    with pytest.raises(ValueError) as e:
        paths.robot_file(name)
    message = str(e.value)
    assert f"unknown robot '{name}'" in message
    assert "known: coman" in message
    assert str(paths.robots_dir()) in message
