#include "cpgwalk/sim/physics_settings.h"

#include <stdexcept>

namespace cpgwalk::sim {

const std::vector<std::string>& physics_preset_names() {
  static const std::vector<std::string> names = {"default", "iterations20"};
  return names;
}

PhysicsSettings physics_preset(const std::string& name) {
  PhysicsSettings p;
  if (name == "default") return p;
  if (name == "iterations20") {
    p.solver_iterations = 20;
    return p;
  }
  std::string accepted;
  for (const std::string& n : physics_preset_names()) accepted += (accepted.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown physics preset '" + name + "' (accepted: " + accepted + ")");
}

}  // namespace cpgwalk::sim
