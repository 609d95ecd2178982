#include "cpgwalk/sim/model/coman_robot.h"

#include <string_view>

#include "cpgwalk/sim/model/robot_file.h"

namespace cpgwalk::sim {

extern const std::string_view kComanRobotFileText;  // coman_robot_text.cpp, generated

const RobotSpec& coman_robot() {
  static const RobotSpec spec = parse_robot_file(kComanRobotFileText, "robots/coman.toml (compiled in)");
  return spec;
}

}  // namespace cpgwalk::sim
