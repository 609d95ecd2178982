#include "cpgwalk/sim/model/coman_spec.h"

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/model/coman_robot.h"
#include "cpgwalk/sim/model/engine_robot.h"

namespace cpgwalk::sim {
namespace {

ComanSpec make_spec() {
  ComanSpec s;
  // The frames robots/coman.toml declares.
  const RobotSpec& robot = coman_robot();
  s.right_sole_frame = robot.right_sole_frame;
  s.left_sole_frame = robot.left_sole_frame;
  s.imu_frame = robot.imu_frame;
  s.torso_frame = robot.torso_frame;
  // The walk engine's Idle pose at COMAN's default parameters: knees bent to the default
  // COM height, feet flat and apart by the default separation. One source for both.
  s.nominal_pose_rad = engine::WalkEngine::standing_pose(engine_config(robot));
  return s;
}

}  // namespace

const ComanSpec& coman_spec() {
  static const ComanSpec spec = make_spec();
  return spec;
}

}  // namespace cpgwalk::sim
