// The paper's four scenarios: the terrain, its moving parts, where the robot starts and
// where objectives may be placed (terrain is generated from the world's seed), and the
// registry that names them.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <string>
#include <vector>

class btMultiBodyDynamicsWorld;
class btCollisionObject;

namespace cpgwalk::sim {

struct PhysicsSettings;
class TerrainParts;  // cpgwalk/sim/terrain/terrain_parts.h

/// Axis-aligned rectangle on the ground plane (m, world frame).
struct Rect {
  double x_min, x_max, y_min, y_max;
  bool contains(double x, double y) const {
    return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
  }
};

enum class ScenarioId { kFlat, kUneven, kTiltingPlatform, kIslands };

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual ScenarioId id() const = 0;
  /// Creates the terrain in `world`. Called once; objects are owned by the scenario and
  /// removed from the world by `destroy`.
  virtual void build(btMultiBodyDynamicsWorld& world, const PhysicsSettings& settings,
                     std::mt19937_64& rng) = 0;
  virtual void destroy(btMultiBodyDynamicsWorld& world) = 0;
  /// Moves kinematic parts to their pose at `t_s` (called before each physics step).
  virtual void update(double /*t_s*/, double /*dt_s*/) {}
  /// Start position on the ground plane (m) and heading (rad).
  virtual Eigen::Vector3d start_xy_yaw() const { return Eigen::Vector3d::Zero(); }
  /// Where objectives may be placed (union of rectangles, m, world frame).
  virtual std::vector<Rect> objective_regions() const = 0;
  virtual bool is_water(const btCollisionObject* /*obj*/) const { return false; }
  /// Pose of the surface the robot starts on: identity for static ground, the platform's
  /// current pose for (c). Lets tests measure motion relative to the support.
  virtual Eigen::Isometry3d support_pose() const { return Eigen::Isometry3d::Identity(); }
  /// The terrain objects (read-only; scene snapshots), or null.
  virtual const TerrainParts* terrain_parts() const { return nullptr; }
};

/// One entry of the scenario registry: everything the project says about a scenario
/// outside its terrain code. Adding a scenario: its ScenarioId, its class in
/// scenarios.cpp, and its row in the registry there; the bindings, cpgwalk-gait and the
/// Python side read the list.
struct ScenarioInfo {
  ScenarioId id;
  std::string letter;  // "a": the paper's label, what runs and results name it by
  std::string name;    // "flat": accepted wherever a letter is
  /// "Flat": the scenario's part of the Gymnasium ids, cpgwalk/<robot>-Flat-v0 (the robot's
  /// part is its robot file's gym_name; the Python side joins them).
  std::string gym_name;
  std::string doc;     // one line
  std::unique_ptr<Scenario> (*make)();
};

/// The scenarios, in ScenarioId order.
const std::vector<ScenarioInfo>& scenario_registry();
/// Accepts a letter or a name. Throws std::invalid_argument naming the valid choices.
const ScenarioInfo& scenario_info(const std::string& letter_or_name);
const ScenarioInfo& scenario_info(ScenarioId id);
/// "a (flat), b (uneven), c (tilting) or d (islands)", `last_joiner` before the last.
std::string scenario_choices(const std::string& last_joiner = " or ");

// Shorthands over the registry.
std::unique_ptr<Scenario> make_scenario(const std::string& letter_or_name);
ScenarioId parse_scenario(const std::string& letter_or_name);
std::string scenario_letter(ScenarioId id);
/// The letters, registry order.
const std::vector<std::string>& scenario_names();

}  // namespace cpgwalk::sim
