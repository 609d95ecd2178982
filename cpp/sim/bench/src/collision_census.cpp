#include "cpgwalk/sim/bench/collision_census.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <utility>

namespace cpgwalk::sim {
namespace {

std::string label(World& world, const btCollisionObject* obj) {
  const int b = world.robot().body_of(obj);
  if (b >= 0) return world.robot().model().bodies[b].name;
  if (world.scenario().is_water(obj)) return "water";
  return std::string("terrain/") + obj->getCollisionShape()->getName();
}

}  // namespace

CollisionCensusResult collision_census(const EnvConfig& config, double sim_seconds, std::uint64_t seed,
                                       double residual_amplitude) {
  if (!(sim_seconds > 0.0 && sim_seconds <= 1e5)) {
    throw std::invalid_argument("collision census: sim_seconds must be in (0, 100000], got " + std::to_string(sim_seconds));
  }
  if (!(residual_amplitude >= 0.0 && residual_amplitude <= 1.0)) {
    throw std::invalid_argument("collision census: residual_amplitude must be in [0, 1], got " +
                                std::to_string(residual_amplitude));
  }
  LocomotionEnv env(config, seed);
  std::vector<float> obs(kObservationSize);
  env.reset(std::nullopt, obs.data());
  std::mt19937_64 rng(seed ^ 0x5eedc0deULL);
  std::uniform_real_distribution<float> u(static_cast<float>(-residual_amplitude), static_cast<float>(residual_amplitude));
  std::map<std::pair<std::string, std::string>, CollisionPairTally> tallies;
  auto tally = [&](World& w, const btCollisionObject* x, const btCollisionObject* y) -> CollisionPairTally& {
    std::string a = label(w, x), b = label(w, y);
    if (b < a) std::swap(a, b);
    CollisionPairTally& t = tallies[{a, b}];
    t.a = a;
    t.b = b;
    return t;
  };
  CollisionCensusResult out;
  const long long steps = std::max(1LL, std::llround(sim_seconds / env.control_period_s()));
  std::vector<CollisionPairTally*> touching_now;
  for (long long s = 0; s < steps; ++s) {
    std::array<float, kActionSize> action{};
    for (float& a : action) a = u(rng);
    bool terminated = false, truncated = false;
    StepInfo info;
    env.step(action.data(), obs.data(), terminated, truncated, info);
    ++out.control_steps;
    World& w = env.world();
    btCollisionWorld& cw = w.collision_world();
    btDispatcher* dispatcher = cw.getDispatcher();
    btBroadphasePairArray& pairs = cw.getBroadphase()->getOverlappingPairCache()->getOverlappingPairArray();
    for (int p = 0; p < pairs.size(); ++p) {
      const auto* x = static_cast<const btCollisionObject*>(pairs[p].m_pProxy0->m_clientObject);
      const auto* y = static_cast<const btCollisionObject*>(pairs[p].m_pProxy1->m_clientObject);
      CollisionPairTally& t = tally(w, x, y);
      ++t.overlapping;
      if (dispatcher->needsCollision(x, y)) ++t.tested;
    }
    touching_now.clear();
    for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
      const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
      if (man->getNumContacts() == 0) continue;
      CollisionPairTally& t = tally(w, man->getBody0(), man->getBody1());
      t.points += man->getNumContacts();
      // A compound against a mesh may hold several manifolds: the pair touches once per step.
      if (std::find(touching_now.begin(), touching_now.end(), &t) == touching_now.end()) {
        ++t.touching;
        touching_now.push_back(&t);
      }
    }
    if (terminated || truncated) {
      ++out.episodes_ended;
      ++out.ends[std::string(terminated ? to_string(info.fall) : "time limit")];
      if (info.fall == FallReason::kNonFootContact) {
        for (CollisionPairTally* t : touching_now) ++t->at_contact_falls;
      }
      env.reset(std::nullopt, obs.data());
    }
  }
  for (auto& [key, t] : tallies) out.pairs.push_back(t);
  std::stable_sort(out.pairs.begin(), out.pairs.end(),
                   [](const CollisionPairTally& x, const CollisionPairTally& y) { return x.tested > y.tested; });
  return out;
}

}  // namespace cpgwalk::sim
