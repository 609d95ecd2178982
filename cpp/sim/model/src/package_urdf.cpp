#include "cpgwalk/sim/model/package_urdf.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace cpgwalk::sim {
namespace fs = std::filesystem;

namespace {

/// One installable package: its name on PyPI and where its wheel puts a model's URDF.
struct UrdfPackage {
  const char* name;
  const char* data_dir;  // below the prefix; the model's folder is inside it
  const char* pip_extra;  // the extra of cpgwalk that installs it
};

// icub-models' wheel installs <prefix>/share/iCub/robots/<model>/model.urdf (its own
// get_model_file() computes the same path from its module's location).
constexpr UrdfPackage kPackages[] = {{"icub-models", "share/iCub/robots", "icub"}};

const UrdfPackage* package_named(const std::string& name) {
  for (const UrdfPackage& p : kPackages) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

std::string known_list() {
  std::string s;
  for (const UrdfPackage& p : kPackages) s += (s.empty() ? "" : ", ") + std::string(p.name);
  return s;
}

}  // namespace

std::vector<std::string> known_urdf_packages() {
  std::vector<std::string> names;
  for (const UrdfPackage& p : kPackages) names.emplace_back(p.name);
  return names;
}

std::string package_urdf_relative_path(const std::string& package, const std::string& model) {
  const UrdfPackage* p = package_named(package);
  if (!p) throw std::invalid_argument("unknown URDF package '" + package + "' (known: " + known_list() + ")");
  return std::string(p->data_dir) + "/" + model + "/model.urdf";
}

std::vector<std::string> default_package_prefixes() {
  std::vector<std::string> candidates;
  if (const char* venv = std::getenv("VIRTUAL_ENV"); venv && *venv) candidates.emplace_back(venv);
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) {
    const fs::path exe(std::string(buf, static_cast<std::size_t>(n)));
    candidates.push_back(exe.parent_path().parent_path().string());
  }
  if (const char* home = std::getenv("HOME"); home && *home) candidates.push_back(std::string(home) + "/.local");
  candidates.emplace_back("/usr/local");
  candidates.emplace_back("/usr");
  std::vector<std::string> prefixes;
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (fs::is_directory(c, ec)) prefixes.push_back(c);
  }
  return prefixes;
}

std::string find_package_urdf(const std::string& package, const std::string& model,
                              const std::vector<std::string>& prefixes) {
  const std::string relative = package_urdf_relative_path(package, model);
  std::string tried;
  for (const std::string& prefix : prefixes) {
    const fs::path file = fs::path(prefix) / relative;
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) return file.string();
    tried += (tried.empty() ? "" : ", ") + file.string();
  }
  const UrdfPackage& p = *package_named(package);
  throw std::runtime_error("the URDF '" + model + "' needs the " + package + " package, which is not installed here: " +
                           "pip install 'cpgwalk[" + p.pip_extra + "]' (or pip install " + package +
                           ") into the environment that runs this; looked for " +
                           (tried.empty() ? relative + " under no existing prefix" : tried));
}

}  // namespace cpgwalk::sim
