// The four scenarios of the paper (Section "Simulated Scenarios").
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <cmath>
#include <stdexcept>

#include "cpgwalk/sim/physics/bullet_eigen.h"
#include "cpgwalk/sim/terrain/scenario.h"
#include "cpgwalk/sim/terrain/terrain_parts.h"

namespace cpgwalk::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

/// Sets the heights within `radius_m` of (cx, cy) to `z`: a level start pad, so that the
/// robot starts standing and the terrain is met by walking.
void level_pad(std::vector<double>& h, int nx, int ny, double spacing_m, double x0, double y0,
               double cx, double cy, double radius_m, double z) {
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (std::hypot(x0 + i * spacing_m - cx, y0 + j * spacing_m - cy) <= radius_m) h[j * nx + i] = z;
    }
  }
}

/// Flat ground under everything, so nothing falls forever.
void add_floor(TerrainParts& parts, btMultiBodyDynamicsWorld& w, double z, double friction,
               int group = kGroupTerrain) {
  parts.add_static(w, std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0), at(0, 0, z),
                   friction, false, group);
}

/// The group of the floor a terrain keeps well below it for loose parts: the robot's fall
/// ends an episode before it could reach it, so under `robot_ignores_floor_under_terrain`
/// the robot's links are not tested against it.
int floor_under_terrain_group(const PhysicsSettings& s) {
  return s.robot_ignores_floor_under_terrain ? kGroupFloorGuard : kGroupTerrain;
}

class ScenarioBase : public Scenario {
 public:
  void destroy(btMultiBodyDynamicsWorld& w) override { parts_.destroy(w); }
  const TerrainParts* terrain_parts() const override { return &parts_; }

 protected:
  TerrainParts parts_;
};

// (a) Flat ground.
class FlatScenario : public ScenarioBase {
 public:
  ScenarioId id() const override { return ScenarioId::kFlat; }
  void build(btMultiBodyDynamicsWorld& w, const PhysicsSettings& s, std::mt19937_64&) override {
    add_floor(parts_, w, 0.0, s.ground_friction);
  }
  std::vector<Rect> objective_regions() const override { return {{-8, 8, -8, 8}}; }
};

// (b) Uneven terrain: a heightfield with heights uniform in [0, 2 cm] every 25 cm (Bullet
// interpolates linearly between them: slopes up to about 5 deg), level within 0.4 m of
// the start.
class UnevenScenario : public ScenarioBase {
 public:
  static constexpr double kHalfSize_m = 10.0, kSpacing_m = 0.25, kBump_m = 0.02, kPad_m = 0.4;
  ScenarioId id() const override { return ScenarioId::kUneven; }
  void build(btMultiBodyDynamicsWorld& w, const PhysicsSettings& s, std::mt19937_64& rng) override {
    const int n = static_cast<int>(std::lround(2 * kHalfSize_m / kSpacing_m)) + 1;
    std::vector<double> h(static_cast<size_t>(n) * n);
    for (double& v : h) v = uniform(rng, 0.0, kBump_m);
    level_pad(h, n, n, kSpacing_m, -kHalfSize_m, -kHalfSize_m, 0, 0, kPad_m, kBump_m / 2);
    parts_.add_heightfield(w, n, n, kSpacing_m, -kHalfSize_m, -kHalfSize_m, std::move(h),
                           s.ground_friction);
    add_floor(parts_, w, -0.5, s.ground_friction, floor_under_terrain_group(s));
  }
  std::vector<Rect> objective_regions() const override { return {{-8, 8, -8, 8}}; }
};

// (c) A 6 x 6 m platform, 0.5 m above the ground, tilting about its top centre. The tilt
// magnitude follows (1 - cos(w1 t)) / 2 * 4.5 deg (so it starts level) and its direction
// drifts as phi0 + w2 t + b sin(w3 t), all drawn from the seed.
class TiltingPlatformScenario : public ScenarioBase {
 public:
  static constexpr double kHalfSize_m = 3.0, kTop_m = 0.5, kThickness_m = 0.2;
  static constexpr double kMaxTilt_rad = 4.5 * kDeg;
  ScenarioId id() const override { return ScenarioId::kTiltingPlatform; }
  void build(btMultiBodyDynamicsWorld& w, const PhysicsSettings& s, std::mt19937_64& rng) override {
    add_floor(parts_, w, 0.0, s.ground_friction);
    auto box = std::make_unique<btBoxShape>(btVector3(kHalfSize_m, kHalfSize_m, kThickness_m / 2));
    box->setMargin(s.collision_margin_m);
    platform_ = parts_.add_static(w, std::move(box), pose_at(0.0), s.ground_friction, true);
    w1_ = 2 * M_PI / uniform(rng, 6.0, 12.0);
    w2_ = uniform(rng, 0.1, 0.4) * (uniform(rng, 0, 1) < 0.5 ? -1 : 1);
    w3_ = uniform(rng, 0.2, 0.6);
    b_ = uniform(rng, 0.0, 1.0);
    phi0_ = uniform(rng, -M_PI, M_PI);
  }
  void update(double t_s, double dt_s) override {
    // Pose at the end of the coming step: Bullet derives the platform's velocity from
    // the change since the previous step, so contacts see it moving.
    current_ = pose_at(t_s + dt_s);
    platform_->setWorldTransform(to_bt(current_));
  }
  double tilt_rad(double t) const { return kMaxTilt_rad * 0.5 * (1.0 - std::cos(w1_ * t)); }
  std::vector<Rect> objective_regions() const override {
    const double r = kHalfSize_m - 0.4;
    return {{-r, r, -r, r}};
  }
  Eigen::Isometry3d support_pose() const override { return top_pose(current_); }

 private:
  Eigen::Isometry3d pose_at(double t) const {
    const double phi = phi0_ + w2_ * t + b_ * std::sin(w3_ * t);
    const Eigen::Vector3d axis(-std::sin(phi), std::cos(phi), 0.0);
    Eigen::Isometry3d top = at(0, 0, kTop_m);
    top.linear() = Eigen::AngleAxisd(tilt_rad(t), axis).toRotationMatrix();
    return top * at(0, 0, -kThickness_m / 2);  // box centre below the pivot
  }
  static Eigen::Isometry3d top_pose(const Eigen::Isometry3d& centre) {
    return centre * at(0, 0, kThickness_m / 2);
  }
  btRigidBody* platform_ = nullptr;
  Eigen::Isometry3d current_ = at(0, 0, kTop_m - kThickness_m / 2);
  double w1_ = 1, w2_ = 0, w3_ = 0, b_ = 0, phi0_ = 0;
};

// (d) Two islands (1 cm bumps every 25 cm on a 3 deg slope rising outwards; the start
// pad keeps the slope without bumps) joined by three
// seesaws (tilting at most 4 deg), in water that ends the episode when touched.
class IslandsScenario : public ScenarioBase {
 public:
  static constexpr double kInner_m = 1.5, kOuter_m = 6.0, kHalfWidth_m = 2.5;
  static constexpr double kShore_m = 0.4;  // island height at its inner edge
  static constexpr double kSpacing_m = 0.25, kBump_m = 0.01, kSlope_rad = 3.0 * kDeg;
  static constexpr double kPlankHalfWidth_m = 0.4, kPlankThickness_m = 0.05;
  static constexpr double kSeesawMax_rad = 4.0 * kDeg;
  static constexpr double kPlankY_m[3] = {-1.6, 0.0, 1.6};

  ScenarioId id() const override { return ScenarioId::kIslands; }
  void build(btMultiBodyDynamicsWorld& w, const PhysicsSettings& s, std::mt19937_64& rng) override {
    const int nx = static_cast<int>(std::lround((kOuter_m - kInner_m) / kSpacing_m)) + 1;
    const int ny = static_cast<int>(std::lround(2 * kHalfWidth_m / kSpacing_m)) + 1;
    for (int side : {-1, 1}) {
      std::vector<double> h(static_cast<size_t>(nx) * ny);
      for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
          const double x = side > 0 ? kInner_m + i * kSpacing_m : -kOuter_m + i * kSpacing_m;
          const double y = -kHalfWidth_m + j * kSpacing_m;
          const double bump = uniform(rng, 0.0, kBump_m);
          const bool on_pad = std::hypot(x - start_xy_yaw().x(), y) <= 0.4;
          h[j * nx + i] = surface_z(x) + (on_pad ? kBump_m / 2 : bump);
        }
      }
      const double x0 = side > 0 ? kInner_m : -kOuter_m;
      parts_.add_heightfield(w, nx, ny, kSpacing_m, x0, -kHalfWidth_m, std::move(h),
                             s.ground_friction);
    }
    for (double y : kPlankY_m) {
      const double half_len = kInner_m - 0.02;  // small gap: a tilted plank clears the shore
      auto box = std::make_unique<btBoxShape>(btVector3(half_len, kPlankHalfWidth_m,
                                                        kPlankThickness_m / 2));
      box->setMargin(s.collision_margin_m);
      const Eigen::Isometry3d pose = at(0, y, kShore_m - kPlankThickness_m / 2);
      btRigidBody* plank = parts_.add_dynamic(w, std::move(box), pose, 10.0, s.ground_friction);
      plank->setDamping(0.0, 0.5);
      parts_.add_hinge_to_ground(w, *plank, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(),
                                 -kSeesawMax_rad, kSeesawMax_rad);
    }
    // A volume from the sea floor to the surface (z = 0), so nothing passes through it.
    auto water = std::make_unique<btBoxShape>(btVector3(10.0, 10.0, 0.25));
    water_ = parts_.add_sensor_volume(w, std::move(water), at(0, 0, -0.25));
    add_floor(parts_, w, -0.5, s.ground_friction, floor_under_terrain_group(s));
  }
  Eigen::Vector3d start_xy_yaw() const override {
    return {-0.5 * (kInner_m + kOuter_m), 0.0, 0.0};
  }
  std::vector<Rect> objective_regions() const override {
    const double m = 0.3;
    std::vector<Rect> r = {{-kOuter_m + m, -kInner_m - m, -kHalfWidth_m + m, kHalfWidth_m - m},
                           {kInner_m + m, kOuter_m - m, -kHalfWidth_m + m, kHalfWidth_m - m}};
    for (double y : kPlankY_m) {
      r.push_back({-kInner_m - m, kInner_m + m, y - kPlankHalfWidth_m + 0.15,
                   y + kPlankHalfWidth_m - 0.15});
    }
    return r;
  }
  bool is_water(const btCollisionObject* obj) const override { return obj == water_; }

 private:
  static double surface_z(double x) {
    return kShore_m + std::tan(kSlope_rad) * (std::abs(x) - kInner_m);
  }
  btCollisionObject* water_ = nullptr;
};

}  // namespace

const std::vector<ScenarioInfo>& scenario_registry() {
  static const std::vector<ScenarioInfo> registry = [] {
    std::vector<ScenarioInfo> r = {
        {ScenarioId::kFlat, "a", "flat", "Flat", "flat ground",
         [] { return std::unique_ptr<Scenario>(std::make_unique<FlatScenario>()); }},
        {ScenarioId::kUneven, "b", "uneven", "Uneven", "uneven ground: bumps of up to 2 cm every 25 cm",
         [] { return std::unique_ptr<Scenario>(std::make_unique<UnevenScenario>()); }},
        {ScenarioId::kTiltingPlatform, "c", "tilting", "Tilting",
         "a platform 0.5 m up, tilting by up to 4.5 deg",
         [] { return std::unique_ptr<Scenario>(std::make_unique<TiltingPlatformScenario>()); }},
        {ScenarioId::kIslands, "d", "islands", "Islands",
         "two islands joined by three seesaws over water",
         [] { return std::unique_ptr<Scenario>(std::make_unique<IslandsScenario>()); }},
    };
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (static_cast<std::size_t>(r[i].id) != i) throw std::logic_error("scenario registry out of ScenarioId order");
    }
    return r;
  }();
  return registry;
}

std::string scenario_choices(const std::string& last_joiner) {
  const std::vector<ScenarioInfo>& r = scenario_registry();
  std::string s;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (i > 0) s += i + 1 == r.size() ? last_joiner : ", ";
    s += r[i].letter + " (" + r[i].name + ")";
  }
  return s;
}

const ScenarioInfo& scenario_info(const std::string& letter_or_name) {
  for (const ScenarioInfo& info : scenario_registry()) {
    if (letter_or_name == info.letter || letter_or_name == info.name) return info;
  }
  throw std::invalid_argument("unknown scenario '" + letter_or_name + "': choose " + scenario_choices());
}

const ScenarioInfo& scenario_info(ScenarioId id) { return scenario_registry().at(static_cast<std::size_t>(id)); }

const std::vector<std::string>& scenario_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const ScenarioInfo& info : scenario_registry()) n.push_back(info.letter);
    return n;
  }();
  return names;
}

ScenarioId parse_scenario(const std::string& letter_or_name) { return scenario_info(letter_or_name).id; }

std::string scenario_letter(ScenarioId id) { return scenario_info(id).letter; }

std::unique_ptr<Scenario> make_scenario(const std::string& letter_or_name) {
  return scenario_info(letter_or_name).make();
}

}  // namespace cpgwalk::sim
