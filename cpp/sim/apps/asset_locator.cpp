#include "asset_locator.h"

#include <cstdlib>
#include <glob.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

namespace cpgwalk::apps {
namespace {

std::string executable_dir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  std::string exe(buf, static_cast<std::size_t>(n));
  const std::size_t slash = exe.rfind('/');
  return slash == std::string::npos ? std::string() : exe.substr(0, slash);
}

std::vector<std::string> glob_paths(const std::string& pattern) {
  std::vector<std::string> out;
  glob_t g{};
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  }
  ::globfree(&g);
  return out;  // glob sorts its matches, so the choice is reproducible
}

/// "/venv/bin/../lib/..." -> "/venv/lib/...", for readable summaries; unchanged on failure.
std::string canonical(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) ? std::string(buf) : path;
}

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

bool is_regular_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string find_coman_model(std::vector<std::string>* searched) {
  auto tried = [&](const std::string& what) {
    if (searched) searched->push_back(what);
  };
  if (const char* env = std::getenv("CPGWALK_ASSETS"); env && *env) {
    const std::string path = std::string(env) + "/" + kComanInAssets;
    tried(path + " (from CPGWALK_ASSETS)");
    return is_regular_file(path) ? path : std::string();
  }
  if (const std::string dir = executable_dir(); !dir.empty()) {
    const std::string pattern = dir + "/../lib*/python3*/*-packages/cpgwalk/assets/" + kComanInAssets;
    tried(pattern);
    for (const std::string& path : glob_paths(pattern)) {
      if (is_regular_file(path)) return canonical(path);
    }
  }
#ifdef CPGWALK_DEFAULT_ASSETS_DIR
  const std::string source = std::string(CPGWALK_DEFAULT_ASSETS_DIR) + "/" + kComanInAssets;
  tried(source);
  if (is_regular_file(source)) return source;
#endif
  return {};
}

std::vector<std::string> robot_directories() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("CPGWALK_ROBOTS"); env && *env) {
    if (is_directory(env)) dirs.emplace_back(env);
    return dirs;
  }
  if (const std::string dir = executable_dir(); !dir.empty()) {
    for (const std::string& path : glob_paths(dir + "/../lib*/python3*/*-packages/cpgwalk/robots")) {
      if (is_directory(path)) dirs.push_back(canonical(path));
    }
  }
#ifdef CPGWALK_DEFAULT_ROBOTS_DIR
  if (is_directory(CPGWALK_DEFAULT_ROBOTS_DIR)) dirs.emplace_back(CPGWALK_DEFAULT_ROBOTS_DIR);
#endif
  return dirs;
}

}  // namespace cpgwalk::apps
