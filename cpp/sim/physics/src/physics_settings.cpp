#include "cpgwalk/sim/physics/physics_settings.h"

#include <stdexcept>
#include <utility>

namespace cpgwalk::sim {
namespace {

/// The presets, in the order they are listed: one table for the names and the settings.
const std::vector<std::pair<std::string, PhysicsSettings>>& presets() {
  static const std::vector<std::pair<std::string, PhysicsSettings>> table = [] {
    PhysicsSettings iterations20;
    iterations20.solver_iterations = 20;
    return std::vector<std::pair<std::string, PhysicsSettings>>{{kDefaultPhysicsPreset, PhysicsSettings{}},
                                                                {"iterations20", iterations20}};
  }();
  return table;
}

}  // namespace

const std::vector<std::string>& physics_preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, settings] : presets()) n.push_back(name);
    return n;
  }();
  return names;
}

PhysicsSettings physics_preset(const std::string& name) {
  for (const auto& [preset, settings] : presets()) {
    if (preset == name) return settings;
  }
  std::string accepted;
  for (const std::string& n : physics_preset_names()) accepted += (accepted.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown physics preset '" + name + "' (accepted: " + accepted + ")");
}

}  // namespace cpgwalk::sim
