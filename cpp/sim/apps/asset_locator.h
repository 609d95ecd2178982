// Where cpgwalk-gait finds the COMAN model when --model is not given, and the robot files. The binary runs
// from two places: the CMake build tree (next to the sources) and a Python environment's
// scripts directory (<prefix>/bin, with the assets in the package's site-packages).
#pragma once

#include <string>
#include <vector>

namespace cpgwalk::apps {

/// The URDF's path inside an assets directory.
inline constexpr const char* kComanInAssets = "coman/coman.urdf";

/// True if `path` exists and is a regular file (or a link to one).
bool is_regular_file(const std::string& path);

/// Searches, in order:
///  1. $CPGWALK_ASSETS/coman/coman.urdf, if the variable is set (and only there: a set
///     but wrong variable is an error, not silently skipped);
///  2. <dir of /proc/self/exe>/../lib{,64}/python3*/{site,dist}-packages/cpgwalk/assets
///     (a pip install into a virtual environment or prefix);
///  3. the source tree's assets, if compiled in (CPGWALK_DEFAULT_ASSETS_DIR).
/// Returns the first existing file, or "" with `searched` listing what was tried.
std::string find_coman_model(std::vector<std::string>* searched);

/// The robots directories, searched in this order (sim::find_robot_file takes them):
///  1. $CPGWALK_ROBOTS, if set (and then only it, as for CPGWALK_ASSETS);
///  2. <dir of /proc/self/exe>/../lib{,64}/python3*/{site,dist}-packages/cpgwalk/robots;
///  3. the source tree's robots/, if compiled in (CPGWALK_DEFAULT_ROBOTS_DIR).
/// Only directories that exist are listed.
std::vector<std::string> robot_directories();

}  // namespace cpgwalk::apps
