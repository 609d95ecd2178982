#include "cpgwalk/sim/model/package_urdf.h"

#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace cpgwalk::sim {
namespace fs = std::filesystem;

std::string package_install_command(const UrdfPackage& package) {
  if (package.install_extra.empty()) return "pip install " + package.name;
  return "pip install 'cpgwalk[" + package.install_extra + "]' (or pip install " + package.name + ")";
}

// <model>/model.urdf is the layout of robotology's wheels (icub-models; its own
// get_model_file() computes the same path from its module's location); a package laid out
// otherwise would need a field for it.
std::string package_urdf_relative_path(const UrdfPackage& package, const std::string& model) {
  return package.share_dir + "/" + model + "/model.urdf";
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

std::string find_package_urdf(const UrdfPackage& package, const std::string& model,
                              const std::vector<std::string>& prefixes) {
  const std::string relative = package_urdf_relative_path(package, model);
  std::string tried;
  for (const std::string& prefix : prefixes) {
    const fs::path file = fs::path(prefix) / relative;
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) return file.string();
    tried += (tried.empty() ? "" : ", ") + file.string();
  }
  throw std::runtime_error("the URDF '" + model + "' needs the " + package.name +
                           " package, which is not installed here: " + package_install_command(package) +
                           " into the environment that runs this; looked for " +
                           (tried.empty() ? relative + " under no existing prefix" : tried));
}

}  // namespace cpgwalk::sim
