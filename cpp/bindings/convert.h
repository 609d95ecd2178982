// Conversions shared by several binding files: sensor snapshots to dicts, world configs
// from keyword arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "cpgwalk/engine/walk_engine.h"
#include "cpgwalk/sim/world/world.h"

namespace cpgwalk::bindings {

/// Every reading as a dict of numpy arrays (quaternions as x, y, z, w).
pybind11::dict sensors_dict(const sim::SensorReadings& s);
/// Every field of the physics settings, by its C++ name.
pybind11::dict physics_dict(const sim::PhysicsSettings& p);
pybind11::dict contact_counts_dict(const sim::ContactCounts& c);

/// COMAN's engine config (robots/coman.toml through sim::engine_config), built once: the
/// Python API's robot where none is given (the engine's own table leaves the robot's rows
/// unset).
const engine::EngineConfig& coman_engine_config();

/// Quaternion as a numpy (x, y, z, w).
Eigen::Vector4d quat_xyzw(const Eigen::Quaterniond& q);

/// A world configuration; unset optionals keep the C++ defaults.
sim::WorldConfig make_config(const std::string& scenario, std::uint64_t seed, const std::string& model,
                             const std::string& physics_preset,
                             std::optional<double> dt, std::optional<int> iterations, double noise,
                             bool coman, bool fixed_base, std::optional<Eigen::Vector3d> base_position,
                             std::optional<double> gravity);

}  // namespace cpgwalk::bindings
