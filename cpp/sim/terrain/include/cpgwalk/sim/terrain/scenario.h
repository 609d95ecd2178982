// The paper's four scenarios: the terrain, its moving parts, where the robot starts and
// where objectives may be placed. Terrain is generated from the world's seed.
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
class TerrainParts;  // src/terrain_parts.h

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

/// Accepts "a".."d" or "flat", "uneven", "tilting", "islands". Throws
/// std::invalid_argument naming the valid choices.
std::unique_ptr<Scenario> make_scenario(const std::string& name);
ScenarioId parse_scenario(const std::string& name);
std::string scenario_letter(ScenarioId id);
const std::vector<std::string>& scenario_names();

}  // namespace cpgwalk::sim
