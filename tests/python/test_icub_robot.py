"""iCub's robot file names its URDF as a model of the icub-models package (the tests install
it: scripts/setup.sh --test): Python finds it through the package's own API, a missing
package is an error naming it and the pip command, and naming or listing the robot needs no
package. The model's own checks (joints, mass, boxes, frames) are the C++ ones
(tests/cpp/test_icub_model.cpp)."""
import sys
from pathlib import Path

import pytest

from cpgwalk import paths, robots


def test_icub_is_a_known_robot_whose_urdf_comes_from_its_package():
    assert "icub" in paths.robot_names()
    icub = robots.robot("icub")
    assert (icub.name, icub.gym_name, icub.num_joints) == ("icub", "ICub", 23)
    assert (icub.urdf_package, icub.urdf_model, icub.urdf_file) == ("icub-models", "iCubErzelli02", None)
    import icub_models
    assert Path(icub.urdf_path) == Path(icub_models.get_model_file("iCubErzelli02"))
    assert Path(icub.urdf_path).is_file()


def test_comans_urdf_is_still_a_path_beside_its_robot_file():
    coman = robots.robot("coman")
    assert coman.urdf_package == "" and coman.urdf_file == coman.urdf_path
    assert Path(coman.urdf_path).is_file()


def test_a_missing_package_names_itself_and_the_pip_command(monkeypatch):
    # None in sys.modules makes `import icub_models` raise ImportError, as without the package.
    monkeypatch.setitem(sys.modules, "icub_models", None)
    icub = robots.robot("icub")  # naming the robot needs no package ...
    with pytest.raises(ValueError) as e:
        icub.urdf_path  # ... its URDF does
    message = str(e.value)
    assert "robot 'icub' needs the icub-models package" in message
    assert "pip install 'cpgwalk[icub]'" in message


def test_a_model_the_package_lacks_is_named():
    with pytest.raises(ValueError, match="the installed icub-models has no model 'iCubNowhere01'"):
        robots.package_urdf("icub-models", "iCubNowhere01", "icub")
    with pytest.raises(ValueError, match="unknown URDF package 'nopkg'"):
        robots.package_urdf("nopkg", "x", "icub")
