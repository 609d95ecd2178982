#include "cpgwalk/sim/model/coman_spec.h"

#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::sim {
namespace {

ComanSpec make_spec() {
  ComanSpec s;
  // The walk engine's Idle pose at its default parameters: knees bent to the default COM
  // height, feet flat and apart by the default separation. One source for both.
  s.nominal_pose_rad = engine::WalkEngine::standing_pose();
  return s;
}

}  // namespace

const ComanSpec& coman_spec() {
  static const ComanSpec spec = make_spec();
  return spec;
}

}  // namespace cpgwalk::sim
