// The robot file parser: TOML (toml++) into a RobotSpec, with every field checked. An error
// names the file, the line and column, the field, the value and what is accepted, e.g.
//   robots/coman.toml:121:15: [standing] fall_height = -0.3: must be in (0, 2] m
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

#include "cpgwalk/sim/model/robot_spec.h"

namespace cpgwalk::sim {

/// A robot file that does not parse or does not validate.
class RobotFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and checks the robot file at `path`; the URDF path in it is relative to its folder.
RobotSpec load_robot_file(const std::string& path);

/// The same for a file's text; `source` names it in messages, `directory` resolves the
/// URDF path ("" leaves it as written).
RobotSpec parse_robot_file(std::string_view text, const std::string& source, const std::string& directory = "");

}  // namespace cpgwalk::sim
