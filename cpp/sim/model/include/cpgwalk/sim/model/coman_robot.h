// COMAN's robot file (robots/coman.toml), parsed once: the spec that worlds, the fall rule
// and the benchmarks read COMAN's facts from. The build compiles the file's text in
// (cpp/sim/CMakeLists.txt), so nothing is looked up at run time.
#pragma once

#include "cpgwalk/sim/model/robot_spec.h"

namespace cpgwalk::sim {

/// COMAN's spec, parsed on first use; the URDF path in it is left relative ("../assets/...").
/// Throws RobotFileError if the compiled-in file does not validate (a build of a bad edit).
const RobotSpec& coman_robot();

}  // namespace cpgwalk::sim
