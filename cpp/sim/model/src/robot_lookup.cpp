#include "cpgwalk/sim/model/robot_lookup.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace cpgwalk::sim {
namespace fs = std::filesystem;

namespace {

/// A name is a file stem, never a path: "../x" or "a/b" would leave the directories.
bool is_plain_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

std::vector<std::string> known_robots(const std::vector<std::string>& directories) {
  std::vector<std::string> names;
  for (const std::string& dir : directories) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->path().extension() == ".toml" && it->is_regular_file(ec)) names.push_back(it->path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

std::string find_robot_file(const std::string& name, const std::vector<std::string>& directories) {
  if (is_plain_name(name)) {
    for (const std::string& dir : directories) {
      const fs::path file = fs::path(dir) / (name + ".toml");
      std::error_code ec;
      if (fs::is_regular_file(file, ec)) return file.string();
    }
  }
  const std::vector<std::string> known = known_robots(directories);
  throw std::invalid_argument("unknown robot '" + name + "' (known: " + (known.empty() ? "none" : joined(known)) +
                              "; searched: " + (directories.empty() ? "no directory" : joined(directories)) + ")");
}

std::string resolve_robot_file(const std::string& name_or_path, const std::vector<std::string>& directories) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".toml") == 0);
  if (!is_path) return find_robot_file(name_or_path, directories);
  std::error_code ec;
  if (!fs::is_regular_file(name_or_path, ec)) {
    throw std::invalid_argument("robot '" + name_or_path + "': no such robot file (a robot is a name, as " +
                                "'coman', or the path of a robot .toml file)");
  }
  return name_or_path;
}

}  // namespace cpgwalk::sim
