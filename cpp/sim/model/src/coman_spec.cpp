#include "cpgwalk/sim/model/coman_spec.h"

#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::sim {
namespace {

ComanSpec make_spec() {
  ComanSpec s;
  // The walk engine's Idle pose at its default parameters: knees bent to the default COM
  // height, feet flat and apart by the default separation. One source for both.
  s.nominal_pose_rad = engine::WalkEngine::standing_pose();
  // Stiff servos everywhere, the ankles less so. An ankle torque beyond what the sole
  // can carry (about 15 N m sideways in single support) tips the foot, and stiff ankles
  // turn small tracking errors into such torques: with ankles at kp 1000 a walk and its
  // mirror image split apart within a second, while at 300 COMAN sways 1.4 cm on the
  // tilting platform (c). Tuned over kp 300-4000 and kd 3-50 on the walking grid, the
  // mirror test (worst joint gap 0.028 rad over 6 action seeds; the test asks < 0.04)
  // and standing in every scenario; at 200 Hz physics no setting kept the mirror test.
  s.default_kp_nm_per_rad.fill(1000.0);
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
