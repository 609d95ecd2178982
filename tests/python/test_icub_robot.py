"""iCub's robot file names its URDF as a model of the icub-models package (the tests install
it: scripts/setup.sh --test): Python finds it through the package's own API, a missing
package is an error naming it and the pip command, and naming or listing the robot needs no
package. Everything about the package is declared in the robot file's [urdf] (a robot from
another package needs no code), and only the declared package's own module is imported.
The model's own checks (joints, mass, boxes, frames) and each [urdf] field's error are the
C++ ones (tests/cpp/test_icub_model.cpp)."""
import sys
import tomllib
from pathlib import Path

import pytest

from cpgwalk import paths, robots
from cpgwalk.paths import robots_dir


def edited_icub(tmp_path, *edits, name="edited_icub"):
    """robots/icub.toml with each (old, new) edit made once (old must occur), written to
    tmp_path: a robot file the package does not ship."""
    text = (robots_dir() / "icub.toml").read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_icub_is_a_known_robot_whose_urdf_comes_from_its_package():
    assert "icub" in paths.robot_names()
    icub = robots.robot("icub")
    assert (icub.name, icub.gym_name, icub.num_joints) == ("icub", "ICub", 23)
    assert icub.urdf_package == robots.UrdfPackage("icub-models", "icub_models", "get_model_file",
                                                   "pip install 'cpgwalk[icub]' (or pip install icub-models)")
    assert (icub.urdf_model, icub.urdf_file) == ("iCubErzelli02", None)
    import icub_models
    assert Path(icub.urdf_path) == Path(icub_models.get_model_file("iCubErzelli02"))
    assert Path(icub.urdf_path).is_file()


def test_comans_urdf_is_still_a_path_beside_its_robot_file():
    coman = robots.robot("coman")
    assert coman.urdf_package is None and coman.urdf_file == coman.urdf_path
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


def test_the_package_and_the_share_dir_c_plus_plus_reads_name_the_same_file():
    # The robot file declares the package twice over (Python's getter, C++'s share_dir):
    # both must find the one URDF of this environment's package.
    urdf = tomllib.loads((robots_dir() / "icub.toml").read_text())["urdf"]
    icub = robots.robot("icub")
    share = Path(sys.prefix) / urdf["share_dir"] / urdf["model"] / "model.urdf"
    assert share.resolve() == Path(icub.urdf_path).resolve()


def test_a_model_the_package_lacks_is_named():
    package = robots.robot("icub").urdf_package
    with pytest.raises(ValueError, match="the installed icub-models has no model 'iCubNowhere01'"):
        robots.package_urdf(package, "iCubNowhere01", "icub")


def test_a_robot_file_naming_another_package_needs_no_code(tmp_path):
    # A package this code has never heard of, declared in the robot file alone and not
    # installed: the robot is named and listed, and its URDF is the missing-package error.
    path = edited_icub(tmp_path, ('"icub-models"', '"acme-robot-models"'), ('"icub_models"', '"acme_robot_models"'),
                       ('"get_model_file"', '"urdf_of"'), ('"share/iCub/robots"', '"share/acme/robots"'),
                       ('install_extra = "icub"', ''))
    bot = robots.robot(str(path))
    assert bot.urdf_package == robots.UrdfPackage("acme-robot-models", "acme_robot_models", "urdf_of",
                                                  "pip install acme-robot-models")
    with pytest.raises(ValueError) as e:
        bot.urdf_path
    assert str(e.value) == ("robot 'icub' needs the acme-robot-models package for its URDF iCubErzelli02, and it is "
                            "not installed: pip install acme-robot-models")


def test_only_the_declared_packages_own_module_is_imported(tmp_path, monkeypatch):
    # A module on the path that records its import: a robot file that names it as the
    # module of icub-models is refused before anything is imported.
    (tmp_path / "planted_module.py").write_text("import sys\nsys.planted_module_ran = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    path = edited_icub(tmp_path, ('"icub_models"', '"planted_module"'))
    with pytest.raises(ValueError) as e:
        robots.robot(str(path)).urdf_path
    assert ("robot 'icub': [urdf] python_module 'planted_module' is not a module of the installed icub-models "
            "(it provides: icub_models)") in str(e.value)
    assert "planted_module" not in sys.modules and not hasattr(sys, "planted_module_ran")


def test_a_getter_the_package_lacks_is_named(tmp_path):
    path = edited_icub(tmp_path, ('"get_model_file"', '"get_no_file"'))
    with pytest.raises(ValueError, match="python_getter 'get_no_file' is no function of icub_models"):
        robots.robot(str(path)).urdf_path


def test_a_bad_urdf_field_is_refused_by_the_parser_naming_file_and_field(tmp_path):
    path = edited_icub(tmp_path, ('"icub_models"', '"icub_models; import os"'))
    with pytest.raises(ValueError) as e:
        robots.robot(str(path))
    assert str(path) in str(e.value)
    assert "[urdf] python_module: 'icub_models; import os' must be an absolute module name" in str(e.value)
