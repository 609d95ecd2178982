// Benchmarks measured in C++ (GIL released): physics throughput, the walk engine alone,
// and the whole controller loop. Each returns a dict of figures.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>

#include "bind.h"
#include "convert.h"
#include "cpgwalk/sim/bench/benchmark.h"
#include "cpgwalk/sim/bench/collision_census.h"
#include "cpgwalk/sim/bench/engine_bench.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::sim;

namespace {

py::dict physics_dict(const PhysicsBenchResult& r) {
  py::dict d;
  d["steps"] = r.steps;
  d["wall_s"] = r.wall_s;
  d["sim_s"] = r.sim_s;
  d["steps_per_s"] = r.steps_per_s();
  d["real_time_factor"] = r.real_time_factor();
  d["min_base_height_m"] = r.min_base_height_m;
  return d;
}

py::dict engine_dict(const EngineBenchResult& r) {
  py::dict d;
  d["updates"] = r.updates;
  d["steps"] = r.steps;
  d["sim_s"] = r.sim_s;
  d["wall_s"] = r.wall_s;
  d["ns_per_update"] = r.ns_per_update;
  d["ns_per_step_start_update"] = r.ns_per_step_start_update;
  d["ns_per_other_update"] = r.ns_per_other_update;
  d["max_ns_per_update"] = r.max_ns_per_update;
  d["fits"] = r.fits;
  d["com_harmonics"] = r.com_harmonics;
  d["fit_samples"] = r.fit_samples;
  d["fit_cold_us"] = r.fit_cold_us;
  d["fit_warm_us"] = r.fit_warm_us;
  d["fit_cold_iterations"] = r.fit_cold_iterations;
  d["fit_warm_iterations"] = r.fit_warm_iterations;
  d["replay_max_error_m"] = r.replay_max_error_m;
  d["com_speed_mps"] = r.com_speed_mps;
  return d;
}

py::dict controller_dict(const ControllerBenchResult& r) {
  py::dict d;
  d["steps"] = r.steps;
  d["physics_steps"] = r.physics_steps;
  d["wall_s"] = r.wall_s;
  d["sim_s"] = r.sim_s;
  d["steps_per_s"] = r.steps_per_s();
  d["real_time_factor"] = r.real_time_factor();
  d["distance_m"] = r.distance_m;
  d["min_base_height_m"] = r.min_base_height_m;
  return d;
}

void check_seconds(double s) {
  if (!(s > 0.0)) throw py::value_error("sim_seconds must be positive");
}

}  // namespace

void bind_bench(py::module_& m) {
  m.def("bench_physics",
        [](const std::string& scenario, const std::string& model_path, double sim_seconds, bool moving_targets,
           int threads, const std::string& physics_preset, std::optional<double> dt, std::optional<int> iterations) {
          if (threads < 1 || threads > kMaxThreads) {
            throw py::value_error("threads must be in [1, " + std::to_string(kMaxThreads) + "]");
          }
          check_seconds(sim_seconds);
          const WorldConfig c =
              make_config(scenario, 1, model_path, physics_preset, dt, iterations, 0.0, true, false, std::nullopt, std::nullopt);
          PhysicsBenchResult r;
          {
            py::gil_scoped_release release;
            r = threads == 1 ? bench_world(c, sim_seconds, moving_targets)
                             : bench_threads(c, threads, sim_seconds, moving_targets);
          }
          return physics_dict(r);
        },
        py::arg("scenario"), py::arg("model_path"), py::arg("sim_seconds") = 10.0, py::arg("moving_targets") = false,
        py::arg("threads") = 1, py::arg("physics_preset") = kDefaultPhysicsPreset, py::arg("time_step_s") = py::none(), py::arg("solver_iterations") = py::none(),
        "Physics throughput, measured in C++ with one world per thread.");

  m.def("bench_engine",
        [](double sim_seconds, double dt_s, const engine::WalkCommand& command, int fit_repeats) {
          check_seconds(sim_seconds);
          EngineBenchResult r;
          {
            py::gil_scoped_release release;
            r = bench_engine(sim_seconds, dt_s, command, fit_repeats);
          }
          return engine_dict(r);
        },
        py::arg("sim_seconds") = 60.0, py::arg("dt_s") = engine::kUpdatePeriod_s, py::arg("command") = bench_walk_command(),
        py::arg("fit_repeats") = 3,
        "WalkEngine.update alone (no physics, synthetic sensors, walking forward) in ns per update, and the "
        "per-step COM fits (fit_com) cold and warm-started in us per fit with their LM iterations.");

  m.def("bench_controller",
        [](const std::string& scenario, const std::string& model_path, double sim_seconds,
           const engine::WalkCommand& command, const std::string& physics_preset) {
          check_seconds(sim_seconds);
          const WorldConfig c =
              make_config(scenario, 1, model_path, physics_preset, std::nullopt, std::nullopt, 0.0, true, false, std::nullopt, std::nullopt);
          ControllerBenchResult r;
          {
            py::gil_scoped_release release;
            r = bench_controller(c, sim_seconds, command);
          }
          return controller_dict(r);
        },
        py::arg("scenario"), py::arg("model_path"), py::arg("sim_seconds") = 10.0,
        py::arg("command") = bench_walk_command(), py::arg("physics_preset") = kDefaultPhysicsPreset,
        "WalkController.step (engine update + its physics steps) per second while walking.");

  m.def("collision_census",
        [](const std::string& scenario, const std::string& model_path, double sim_seconds, std::uint64_t seed,
           double residual_amplitude, double push_force_n, double observation_noise, const std::string& physics_preset) {
          check_seconds(sim_seconds);
          EnvConfig c;
          c.scenario = scenario;
          c.model_path = model_path;
          c.physics = sim::physics_preset(physics_preset);
          c.push_force_n = push_force_n;
          c.observation_noise = observation_noise;
          CollisionCensusResult r;
          {
            py::gil_scoped_release release;
            r = collision_census(c, sim_seconds, seed, residual_amplitude);
          }
          py::dict d;
          d["control_steps"] = r.control_steps;
          d["episodes_ended"] = r.episodes_ended;
          d["ends"] = r.ends;
          py::list pairs;
          for (const CollisionPairTally& t : r.pairs) {
            py::dict p;
            p["a"] = t.a;
            p["b"] = t.b;
            p["overlapping"] = t.overlapping;
            p["tested"] = t.tested;
            p["touching"] = t.touching;
            p["points"] = t.points;
            p["at_contact_falls"] = t.at_contact_falls;
            pairs.append(p);
          }
          d["pairs"] = pairs;
          return d;
        },
        py::arg("scenario"), py::arg("model_path"), py::arg("sim_seconds") = 60.0, py::arg("seed") = 0,
        py::arg("residual_amplitude") = 0.3, py::arg("push_force_n") = 0.0, py::arg("observation_noise") = 0.0,
        py::arg("physics_preset") = kDefaultPhysicsPreset,
        "Which collision pairs Bullet holds (broadphase), tests (narrow phase) and finds touching at every control "
        "step of one learning env under random residuals, and which touch when an episode ends by a non-foot "
        "contact (cpp/sim/bench/include/cpgwalk/sim/bench/collision_census.h). A diagnostic, not a speed figure.");
}

}  // namespace cpgwalk::bindings
