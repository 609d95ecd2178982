// URDFs from installed packages: a robot file may name its URDF as a model of a package
// ([urdf] package = "icub-models", model = "iCubErzelli02") rather than a path, because the
// package's license (CC-BY-SA) and size keep its files out of this repository.
//
// Python resolves the path through the package's own API (cpgwalk.robots, which calls
// icub_models.get_model_file) and hands it to C++ explicitly. C++ code without Python
// (cpgwalk-gait, the ctest tests) looks where pip puts the package's data files: pip
// installs icub-models' data under <prefix>/share/iCub, with <prefix> the environment the
// package went into, so the search is a list of prefixes.
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::sim {

/// The packages a robot file's [urdf] package may name, for messages and checks.
std::vector<std::string> known_urdf_packages();

/// The data path of `model` inside a prefix for a known package
/// ("share/iCub/robots/<model>/model.urdf" for icub-models); throws std::invalid_argument
/// for an unknown package.
std::string package_urdf_relative_path(const std::string& package, const std::string& model);

/// The prefixes searched, in order: $VIRTUAL_ENV (an activated virtual environment), the
/// directory above the running executable (<venv>/bin/cpgwalk-gait -> <venv>), $HOME/.local
/// (pip install --user), /usr/local and /usr. Only existing directories are listed.
std::vector<std::string> default_package_prefixes();

/// The first <prefix>/<package_urdf_relative_path> that is a file. Throws std::runtime_error
/// naming the package, the model, the pip command and every path tried if there is none.
std::string find_package_urdf(const std::string& package, const std::string& model,
                              const std::vector<std::string>& prefixes);

}  // namespace cpgwalk::sim
