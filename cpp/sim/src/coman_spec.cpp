#include "cpgwalk/sim/coman_spec.h"

namespace cpgwalk::sim {
namespace {

ComanSpec make_spec() {
  ComanSpec s;
  JointArray& q = s.nominal_pose_rad;
  q.fill(0.0);
  // Legs: thigh forward, knee flexed, foot kept flat (ankle = hip - knee).
  for (int first : {kRightLegFirst, kLeftLegFirst}) {
    q[first + 0] = -0.35;  // HipSag
    q[first + 3] = 0.70;   // KneeSag
    q[first + 5] = -0.35;  // AnkSag
  }
  // Arms slightly out and elbows slightly bent, clear of the hips.
  q[kRShLat] = -0.15;
  q[kLShLat] = 0.15;
  q[kRElbj] = -0.4;
  q[kLElbj] = -0.4;
  s.default_kp_per_s.fill(40.0);
  s.default_kd.fill(1.0);
  return s;
}

}  // namespace

const ComanSpec& coman_spec() {
  static const ComanSpec spec = make_spec();
  return spec;
}

}  // namespace cpgwalk::sim
