// The learning environment: BatchedEnv (N C++ envs on a thread pool) writing into numpy
// buffers it owns, plus the layouts and symmetry maps as module constants.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "bind.h"
#include "bind_env.h"
#include "checks.h"
#include "cpgwalk/sim/env/batched_env.h"
#include "cpgwalk/sim/env/env_layout.h"
#include "cpgwalk/sim/env/mlp_policy.h"
#include "cpgwalk/sim/model/robot_file.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::sim;

namespace {

py::list blocks(const std::vector<LayoutBlock>& bs) {
  py::list out;
  for (const LayoutBlock& b : bs) {
    py::dict d;
    d["name"] = b.name;
    d["offset"] = b.offset;
    d["size"] = b.size;
    d["unit"] = b.unit;
    d["scale"] = b.scale;  // NaN where the entries differ: see "scales"
    d["doc"] = b.doc;
    d["scales"] = b.scales;
    out.append(d);
  }
  return out;
}

}  // namespace

namespace {

/// One value per env from `obj`: a single value for all, or a list of exactly n.
template <typename T>
std::vector<T> per_env(const py::object& obj, const char* name, int n) {
  auto one = [&](const py::handle& h, const std::string& what) -> T {
    if constexpr (std::is_same_v<T, std::string>) {
      if (!py::isinstance<py::str>(h)) {
        throw py::type_error(what + ": expected a scenario name, got " + std::string(py::str(py::type::of(h).attr("__name__"))));
      }
      return h.cast<std::string>();
    } else {
      return number_arg(h, what.c_str());
    }
  };
  if (py::isinstance<py::str>(obj) || !py::isinstance<py::sequence>(obj)) {
    return std::vector<T>(static_cast<std::size_t>(n), one(obj, name));
  }
  const py::sequence seq = obj.cast<py::sequence>();
  if (static_cast<int>(seq.size()) != n) {
    throw py::value_error(std::string(name) + ": a list needs one entry per env (num_envs = " + std::to_string(n) +
                          "), got " + std::to_string(seq.size()));
  }
  std::vector<T> out;
  for (std::size_t i = 0; i < seq.size(); ++i) out.push_back(one(seq[i], std::string(name) + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

void bind_env(py::module_& m) {
  m.attr("OBSERVATION_SIZE") = kObservationSize;
  m.attr("ACTION_SIZE") = kActionSize;
  m.attr("OBSERVATION_CLIP") = kObservationClip;
  m.attr("OBSERVATION_BLOCKS") = blocks(observation_blocks());
  m.attr("ACTION_BLOCKS") = blocks(action_blocks());
  m.attr("ACTION_SCALES") = action_scales();
  py::list syms;
  for (const Symmetry& s : symmetries()) {
    py::dict d;
    d["name"] = s.observation.name;
    d["obs_source"] = s.observation.source;
    d["obs_sign"] = s.observation.sign;
    d["act_source"] = s.action.source;
    d["act_sign"] = s.action.sign;
    syms.append(d);
  }
  m.attr("SYMMETRIES") = syms;
  py::list reasons;
  for (FallReason r : {FallReason::kNone, FallReason::kDiverged, FallReason::kWater, FallReason::kNonFootContact,
                       FallReason::kTooLow, FallReason::kTilted}) {
    reasons.append(std::string(to_string(r)));
  }
  m.attr("FALL_REASONS") = reasons;
  m.attr("PUSH_FALL_WINDOW_S") = EnvConfig{}.push_fall_window_s;
  // Index -> name of take_push_events()'s coded columns.
  py::list walk_states, outcomes;
  for (engine::WalkState s : {engine::WalkState::kIdle, engine::WalkState::kInitSingleSupport,
                              engine::WalkState::kSingleSupport, engine::WalkState::kInitDoubleSupport,
                              engine::WalkState::kDoubleSupport}) {
    walk_states.append(std::string(engine::to_string(s)));
  }
  for (const char* o : {"pending", "survived", "fell", "cut"}) outcomes.append(o);
  m.attr("WALK_STATES") = walk_states;
  m.attr("PUSH_OUTCOMES") = outcomes;
  m.attr("MAX_ENVS") = kMaxEnvs;
  m.attr("MAX_STEP_ADJUSTMENT_GAIN") = engine::kMaxStepAdjustmentGain;
  m.attr("MAX_STEP_ADJUSTMENT_M") = engine::kMaxStepAdjustment_m;
  m.attr("MAX_THREADS") = kMaxThreads;
  m.def("check_seed", [](const py::object& seed, const std::string& name) { return seed_arg(seed, name.c_str()); },
        py::arg("seed"), py::arg("name") = "seed",
        "The seed as an int if it is an integer in [0, 2**64 - 1]; TypeError or ValueError naming it otherwise.");

  const EnvConfig d;  // the keyword defaults are EnvConfig's
  py::class_<PyBatchedEnv>(m, "BatchedEnv",
                           "N learning environments stepped in C++ by a thread pool, with auto-reset.")
      .def(py::init([](const py::object& scenario, const py::object& num_envs, const py::object& num_threads,
                       const py::object& seed, const std::string& robot_file, const std::string& model_path,
                       const py::object& max_episode_s,
                       const py::object& observation_noise, const py::object& push_force_n,
                       const py::object& push_interval_s, const py::object& push_duration_s,
                       const py::object& engine_updates_per_step, const py::object& residual_cutoff_hz,
                       const std::string& physics_preset, const py::object& push_interval_jitter_s,
                       const py::object& push_force_min_fraction, const py::object& push_fall_window_s,
                       bool record_pushes, const py::object& step_adjustment_gain,
                       const py::object& step_adjustment_max_m, const py::object& step_adjustment_deadband_m) {
             // Bounds before any thread starts or world is built (the C++ side checks them too).
             const int n = static_cast<int>(integer_arg(num_envs, "num_envs", 1, kMaxEnvs));
             const int threads = static_cast<int>(integer_arg(num_threads, "num_threads", 1, kMaxThreads));
             EnvConfig c;
             // One spec for the whole batch, read (and checked) before any world is built.
             if (!robot_file.empty()) c.robot = std::make_shared<const RobotSpec>(load_robot_file(robot_file));
             c.model_path = model_path;
             c.physics = sim::physics_preset(physics_preset);
             c.max_episode_s = number_arg(max_episode_s, "max_episode_s");
             c.observation_noise = number_arg(observation_noise, "observation_noise");

             c.push_interval_s = number_arg(push_interval_s, "push_interval_s");
             c.push_duration_s = number_arg(push_duration_s, "push_duration_s");
             c.push_interval_jitter_s = number_arg(push_interval_jitter_s, "push_interval_jitter_s");
             c.push_force_min_fraction = number_arg(push_force_min_fraction, "push_force_min_fraction");
             c.push_fall_window_s = number_arg(push_fall_window_s, "push_fall_window_s");
             c.record_pushes = record_pushes;
             c.engine_updates_per_step = static_cast<int>(integer_arg(engine_updates_per_step,
                                                                      "engine_updates_per_step", 1, 100));
             c.residual_cutoff_hz = number_arg(residual_cutoff_hz, "residual_cutoff_hz");
             c.step_adjustment.gain = number_arg(step_adjustment_gain, "step_adjustment_gain");
             c.step_adjustment.max_m = number_arg(step_adjustment_max_m, "step_adjustment_max_m");
             c.step_adjustment.deadband_m = number_arg(step_adjustment_deadband_m, "step_adjustment_deadband_m");
             // A scenario or push force for every env, or one list entry per env.
             const std::vector<std::string> scenarios = per_env<std::string>(scenario, "scenario", n);
             const std::vector<double> forces = per_env<double>(push_force_n, "push_force_n", n);
             std::vector<EnvConfig> configs(static_cast<std::size_t>(n), c);
             for (int i = 0; i < n; ++i) {
               configs[i].scenario = scenarios[i];
               configs[i].push_force_n = forces[i];
             }
             return std::make_unique<PyBatchedEnv>(configs, threads, seed_arg(seed, "seed"));
           }),
           py::arg("scenario") = d.scenario, py::arg("num_envs") = 1, py::arg("num_threads") = 1,
           py::arg("seed") = 0, py::kw_only(), py::arg("robot_file") = "", py::arg("model_path") = "",
           py::arg("max_episode_s") = d.max_episode_s,
           py::arg("observation_noise") = d.observation_noise, py::arg("push_force_n") = d.push_force_n,
           py::arg("push_interval_s") = d.push_interval_s, py::arg("push_duration_s") = d.push_duration_s,
           py::arg("engine_updates_per_step") = d.engine_updates_per_step,
           py::arg("residual_cutoff_hz") = d.residual_cutoff_hz, py::arg("physics_preset") = kDefaultPhysicsPreset,
           py::arg("push_interval_jitter_s") = d.push_interval_jitter_s,
           py::arg("push_force_min_fraction") = d.push_force_min_fraction,
           py::arg("push_fall_window_s") = d.push_fall_window_s, py::arg("record_pushes") = d.record_pushes,
           py::arg("step_adjustment_gain") = d.step_adjustment.gain,
           py::arg("step_adjustment_max_m") = d.step_adjustment.max_m,
           py::arg("step_adjustment_deadband_m") = d.step_adjustment.deadband_m)
      .def_property_readonly("num_envs", [](const PyBatchedEnv& e) { return e.env->num_envs(); })
      .def_property_readonly("num_threads", [](const PyBatchedEnv& e) { return e.env->num_threads(); })
      .def_property_readonly("control_period_s", [](PyBatchedEnv& e) { return e.env->env(0).control_period_s(); })
      .def("reset",
           [](PyBatchedEnv& e, const py::object& seed_obj) {
             const std::optional<std::uint64_t> seed =
                 seed_obj.is_none() ? std::nullopt : std::optional<std::uint64_t>(seed_arg(seed_obj, "seed"));
             float* out = e.obs.mutable_data();
             {
               py::gil_scoped_release release;
               e.env->reset(seed, out);
             }
             return e.obs;
           },
           py::arg("seed") = py::none(),
           "Resets every env (env i reseeded with seed + i if a seed is given); returns the "
           "observation buffer [N, OBSERVATION_SIZE].")
      .def("step",
           [](PyBatchedEnv& e, const py::handle& actions) {
             const int n = e.env->num_envs();
             auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(actions);
             if (!a) throw py::type_error("actions: expected a numeric array");
             if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != kActionSize) {
               std::string got = "(";
               for (py::ssize_t k = 0; k < a.ndim(); ++k) got += (k ? ", " : "") + std::to_string(a.shape(k));
               got += a.ndim() == 1 ? ",)" : ")";
               throw py::value_error("actions: expected shape (" + std::to_string(n) + ", " +
                                     std::to_string(kActionSize) + ") (num_envs, ACTION_SIZE), got " + got);
             }
             BatchOutputs out{e.obs.mutable_data(), e.rewards.mutable_data(),
                              reinterpret_cast<std::uint8_t*>(e.terminated.mutable_data()),
                              reinterpret_cast<std::uint8_t*>(e.truncated.mutable_data()),
                              e.final_obs.mutable_data(), e.fall_reasons.mutable_data(),
                              e.episode_s.mutable_data(), e.conquered.mutable_data()};
             const float* act = a.data();
             {
               py::gil_scoped_release release;
               e.env->step(act, out);
             }
             return py::make_tuple(e.obs, e.rewards, e.terminated, e.truncated, e.final_obs,
                                   e.fall_reasons, e.episode_s, e.conquered);
           },
           py::arg("actions"),
           "One control step of every env (GIL released). Returns the buffers (observations, "
           "rewards, terminated, truncated, final_observations, fall_reasons, episode_seconds, "
           "conquered); an env whose episode ended was reset in the same call.")
      .def("robot_xy_yaw", [](PyBatchedEnv& e, int i) { return e.env_at(i).robot_xy_yaw(); }, py::arg("i"))
      .def("objective",
           [](PyBatchedEnv& e, int i) {
             const Objective& o = e.env_at(i).task().objective();
             return py::make_tuple(o.x_m, o.y_m, o.theta_rad);
           },
           py::arg("i"), "World-frame objective (x m, y m, theta rad) of env i.")
      .def("episode_time_s", [](PyBatchedEnv& e, int i) { return e.env_at(i).world().time_s(); }, py::arg("i"))
      .def("set_push_force_n",
           [](PyBatchedEnv& e, const py::object& force_n) {
             const int n = e.env->num_envs();
             // All checked before any env changes.
             const std::vector<double> forces = per_env<double>(force_n, "push_force_n", n);
             for (int i = 0; i < n; ++i) {
               if (!(forces[i] >= 0.0) || !std::isfinite(forces[i])) {
                 throw py::value_error("push_force_n[" + std::to_string(i) + "] = " + std::to_string(forces[i]) +
                                       ": must be a finite number >= 0 (N)");
               }
             }
             for (int i = 0; i < n; ++i) e.env->env(i).set_push_force_n(forces[i]);
           },
           py::arg("push_force_n"),
           "The push magnitude (N) of every env from its next push on: one value, or one per env.")
      .def("take_push_events",
           [](PyBatchedEnv& e) {
             std::vector<std::pair<int, PushEvent>> events;
             {
               py::gil_scoped_release release;
               events = e.env->take_push_events();
             }
             const auto n = static_cast<py::ssize_t>(events.size());
             py::array_t<std::int64_t> env(n), state(n), support(n), outcome(n), fall(n);
             py::array_t<double> at(n), force(n), direction(n), phase(n), step_time(n), fall_after(n);
             for (py::ssize_t k = 0; k < n; ++k) {
               const auto& [i, p] = events[static_cast<std::size_t>(k)];
               env.mutable_at(k) = i;
               at.mutable_at(k) = p.episode_s;
               force.mutable_at(k) = p.force_n;
               direction.mutable_at(k) = p.direction_rad;
               state.mutable_at(k) = static_cast<int>(p.walk_state);
               support.mutable_at(k) = static_cast<int>(p.support_foot);
               phase.mutable_at(k) = p.phase;
               step_time.mutable_at(k) = p.step_time_s;
               outcome.mutable_at(k) = static_cast<int>(p.outcome);
               fall.mutable_at(k) = static_cast<int>(p.fall);
               fall_after.mutable_at(k) = p.fall_after_s;
             }
             py::dict d;
             d["env"] = env; d["episode_s"] = at; d["force_n"] = force; d["direction_rad"] = direction;
             d["walk_state"] = state; d["support_foot"] = support; d["phase"] = phase;
             d["step_time_s"] = step_time; d["outcome"] = outcome; d["fall_reason"] = fall;
             d["fall_after_s"] = fall_after;
             return d;
           },
           "The pushes settled since the last call in every env (record_pushes=True; empty otherwise): "
           "a dict of arrays, one entry per push: env, episode_s, force_n, direction_rad (of the force in the "
           "robot's heading frame: 0 forward, +pi/2 to its left), walk_state (index into WALK_STATES), "
           "support_foot (0 right, 1 left), phase (through the step, [0, 1)), step_time_s, outcome (index into "
           "PUSH_OUTCOMES), fall_reason (index into FALL_REASONS), fall_after_s (-1 unless it fell).")
      .def("push_counts",
           [](PyBatchedEnv& e) {
             const int n = e.env->num_envs();
             py::array_t<std::int64_t> pushes(n), falls(n);
             for (int i = 0; i < n; ++i) {
               pushes.mutable_at(i) = e.env->env(i).push_count();
               falls.mutable_at(i) = e.env->env(i).push_falls();
             }
             return py::make_tuple(pushes, falls);
           },
           "(pushes, push_falls), int64 [N]: pushes started in each env since it was built, and the "
           "falls within push_fall_window_s of one.");

  py::class_<MlpPolicy>(m, "MlpPolicy",
                        "A policy exported as plain text (cpgwalk export-policy), evaluated in C++ with Eigen.")
      .def(py::init([](const std::string& path) {
             try {
               return std::make_unique<MlpPolicy>(path);
             } catch (const std::runtime_error& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("path"))
      .def_property_readonly("observation_size", &MlpPolicy::observation_size)
      .def_property_readonly("action_size", &MlpPolicy::action_size)
      .def_property_readonly("physics_preset", &MlpPolicy::physics_preset,
                             "The physics preset the policy was trained under ('' for a format 1 file).")
      .def_property_readonly(
          "step_adjustment",
          [](const MlpPolicy& p) {
            const engine::StepAdjustment& sa = p.step_adjustment();
            return py::make_tuple(sa.gain, sa.max_m, sa.deadband_m);
          },
          "The engine's step adjustment (gain, max_m, deadband_m) the policy was trained with; gain 0 (off) "
          "for a file that records none.")
      .def("act",
           [](const MlpPolicy& p, const py::handle& obs) {
             const py::array arr = py::array::ensure(obs);
             if (!arr || arr.ndim() != 2) throw py::value_error("observations: expected a 2-D array [N, O]");
             const Eigen::MatrixXd o = matrix_arg(obs, arr.shape(0), p.observation_size(), "observations");
             Eigen::MatrixXd out(o.rows(), p.action_size());
             for (Eigen::Index i = 0; i < o.rows(); ++i) out.row(i) = p.act(o.row(i).transpose()).transpose();
             return out;
           },
           py::arg("observations"), "Mean actions [N, A] for raw observations [N, O].");
}

}  // namespace cpgwalk::bindings
