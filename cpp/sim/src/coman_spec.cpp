#include "cpgwalk/sim/coman_spec.h"

#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::sim {
namespace {

ComanSpec make_spec() {
  ComanSpec s;
  // The walk engine's Idle pose at its default parameters: knees bent to the default COM
  // height, feet flat and apart by the default separation. One source for both.
  s.nominal_pose_rad = engine::WalkEngine::standing_pose();
  // Stiff servos everywhere but the ankles. An ankle torque beyond what the sole can
  // carry (about 15 N m sideways in single support) tips the foot, and stiffer ankles
  // turn small tracking errors into such torques: with ankles at kp 1000 the walks and
  // their mirror images split apart within a second; at 300 COMAN leans off its 3 deg
  // slope in scenario (d). Tuned over kp 300-2000 on the walking grid, the mirror test
  // and standing in every scenario.
  s.default_kp_nm_per_rad.fill(2000.0);
  s.default_kd_nms_per_rad.fill(20.0);
  for (int j : {kRAnkLat, kRAnkSag, kLAnkLat, kLAnkSag}) {
    s.default_kp_nm_per_rad[j] = 500.0;
    s.default_kd_nms_per_rad[j] = 5.0;
  }
  return s;
}

}  // namespace

const ComanSpec& coman_spec() {
  static const ComanSpec spec = make_spec();
  return spec;
}

}  // namespace cpgwalk::sim
