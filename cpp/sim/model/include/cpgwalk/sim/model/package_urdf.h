// URDFs from installed packages: a robot file may name its URDF as a model of a package
// rather than a path, because the package's license (iCub's: CC-BY-SA) and size keep its
// files out of this repository. The robot file's [urdf] section declares everything both
// languages need to find it (robots/icub.toml; robot_file_model.cpp checks each field), so
// a robot from another package is a robot file and no code.
//
// Python resolves the path through the package's own API (cpgwalk.robots calls
// <python_module>.<python_getter>(model)) and hands it to C++ explicitly. C++ code without
// Python (cpgwalk-gait, the ctest tests) looks where pip puts the package's data files:
// <prefix>/<share_dir>/<model>/model.urdf, with <prefix> the environment the package went
// into, so the search is a list of prefixes.
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::sim {

/// An installed package that provides URDFs, as a robot file's [urdf] declares it.
struct UrdfPackage {
  std::string name;           // the pip distribution ("icub-models"); "" when [urdf] gives a path
  std::string share_dir;      // below an install prefix, holding <model>/model.urdf ("share/iCub/robots")
  std::string python_module;  // Python imports it (a dotted identifier: "icub_models") ...
  std::string python_getter;  // ... and calls <python_module>.<python_getter>(model) for the path
  std::string install_extra;  // cpgwalk's extra that installs it ("icub"), "" for none
};

/// How to install `package`, for missing-package messages: "pip install 'cpgwalk[icub]' (or
/// pip install icub-models)", or "pip install <name>" for a package with no extra.
std::string package_install_command(const UrdfPackage& package);

/// The data path of `model` inside a prefix: <share_dir>/<model>/model.urdf.
std::string package_urdf_relative_path(const UrdfPackage& package, const std::string& model);

/// The prefixes searched, in order: $VIRTUAL_ENV (an activated virtual environment), the
/// directory above the running executable (<venv>/bin/cpgwalk-gait -> <venv>), $HOME/.local
/// (pip install --user), /usr/local and /usr. Only existing directories are listed.
std::vector<std::string> default_package_prefixes();

/// The first <prefix>/<package_urdf_relative_path> that is a file. Throws std::runtime_error
/// naming the package, the model, the pip command and every path tried if there is none.
std::string find_package_urdf(const UrdfPackage& package, const std::string& model,
                              const std::vector<std::string>& prefixes);

}  // namespace cpgwalk::sim
