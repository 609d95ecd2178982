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
    PhysicsSettings anchor;
    anchor.friction_anchor = true;
    // 1/200 s needs the leg servos inside the solver (an explicit PD at this step rings),
    // and of the iteration counts measured only 12 passes every proof with it.
    PhysicsSettings dt200_rows;
    dt200_rows.time_step_s = 1.0 / 200.0;
    dt200_rows.solver_iterations = 12;
    dt200_rows.servo_rows_on_legs = true;
    dt200_rows.articulated_warmstarting_factor = 0.85;
    dt200_rows.global_cfm = 1e-4;
    dt200_rows.friction_anchor = true;
    PhysicsSettings dt200_pruned = dt200_rows;
    dt200_pruned.self_collision_below_knees_only = true;
    dt200_pruned.robot_ignores_floor_under_terrain = true;
    PhysicsSettings dt200_fast = dt200_pruned;
    dt200_fast.servo_rows_from_mass_matrix = true;
    return std::vector<std::pair<std::string, PhysicsSettings>>{{kDefaultPhysicsPreset, PhysicsSettings{}},
                                                                {"iterations20", iterations20},
                                                                {"anchor", anchor},
                                                                {"dt200_rows", dt200_rows},
                                                                {"dt200_pruned", dt200_pruned},
                                                                {"dt200_fast", dt200_fast}};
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
