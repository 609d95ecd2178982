// Robots by name: robot `name` is the file <name>.toml in one of the robots directories
// (the source tree's robots/, the installed package's cpgwalk/robots). The callers know
// the directories (cpgwalk-gait: apps/asset_locator.h; Python: cpgwalk.paths).
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::sim {

/// The robot file of `name` in the first of `directories` that holds one. Throws
/// std::invalid_argument naming the robot, the known robots (every <name>.toml in the
/// directories) and the directories searched.
std::string find_robot_file(const std::string& name, const std::vector<std::string>& directories);

/// The robot file a --robot value names: the value itself if it is a path (it holds a '/' or
/// ends in ".toml"), else find_robot_file(value, directories). Throws std::invalid_argument
/// naming the value (for a name: also the known robots) if there is no such file.
std::string resolve_robot_file(const std::string& name_or_path, const std::vector<std::string>& directories);

/// Every robot name in `directories`, sorted, without repeats.
std::vector<std::string> known_robots(const std::vector<std::string>& directories);

}  // namespace cpgwalk::sim
