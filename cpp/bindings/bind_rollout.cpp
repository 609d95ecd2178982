// Rollouts in C++: RolloutPolicy (the learner's policy, from its arrays) and
// BatchedEnv.rollout (T steps of every env with that policy, GIL released). Added as a
// method of _core.BatchedEnv, so bind_env must run first.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bind.h"
#include "bind_env.h"
#include "checks.h"
#include "cpgwalk/sim/env/policy_rollout.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::sim;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

/// A float32 C-contiguous array of exactly `shape` (-1: any size), or an error naming it.
FloatArray float_array(const py::handle& obj, const std::vector<py::ssize_t>& shape, const std::string& name,
                       const std::string& meaning) {
  if (!py::isinstance<py::array>(obj) && !py::isinstance<py::sequence>(obj)) {
    throw py::type_error(name + ": expected a numeric array, got " +
                         std::string(py::str(py::type::of(obj).attr("__name__"))));
  }
  FloatArray a = FloatArray::ensure(obj);
  if (!a) throw py::type_error(name + ": expected a numeric array");
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t k = 0; ok && k < shape.size(); ++k) ok = shape[k] < 0 || a.shape(k) == shape[k];
  if (!ok) {
    std::string want = "(";
    for (std::size_t k = 0; k < shape.size(); ++k) {
      want += (k ? ", " : "") + (shape[k] < 0 ? std::string("any") : std::to_string(shape[k]));
    }
    want += shape.size() == 1 ? ",)" : ")";
    throw py::value_error(name + ": expected shape " + want + " " + meaning + ", got " + shape_text(a));
  }
  return a;
}

std::vector<float> to_vector(const FloatArray& a) { return std::vector<float>(a.data(), a.data() + a.size()); }

RolloutPolicy make_policy(const py::sequence& layers, const std::string& activation, const py::handle& obs_mean,
                          const py::handle& obs_std, double obs_clip, const py::handle& action_std) {
  std::vector<RolloutLayer> ls;
  for (std::size_t l = 0; l < layers.size(); ++l) {
    const std::string name = "layers[" + std::to_string(l) + "]";
    const py::object item = layers[l];
    if (!py::isinstance<py::sequence>(item) || py::len(item) != 2) {
      throw py::type_error(name + ": expected a (weight [out, in], bias [out]) pair");
    }
    const py::sequence pair = item.cast<py::sequence>();
    const FloatArray w = float_array(pair[0], {-1, -1}, name + " weight", "(outputs, inputs)");
    const FloatArray b = float_array(pair[1], {w.shape(0)}, name + " bias", "(outputs,)");
    ls.push_back({static_cast<int>(w.shape(1)), static_cast<int>(w.shape(0)), to_vector(w), to_vector(b)});
  }
  const FloatArray mean = float_array(obs_mean, {-1}, "obs_mean", "(observation size,)");
  const FloatArray std = float_array(obs_std, {mean.shape(0)}, "obs_std", "(observation size,)");
  const FloatArray astd = float_array(action_std, {-1}, "action_std", "(action size,)");
  return RolloutPolicy(ls, activation_from_name(activation), to_vector(mean), to_vector(std),
                       static_cast<float>(finite_arg(obs_clip, "obs_clip")), to_vector(astd));
}

}  // namespace

void bind_rollout(py::module_& m) {
  m.attr("MAX_ROLLOUT_STEPS") = kMaxRolloutSteps;
  py::class_<RolloutPolicy>(m, "RolloutPolicy",
                            "The learner's Gaussian policy for one rollout in C++: float32 normalizer, MLP, "
                            "action = mean + noise * std (cpp/sim/env/include/cpgwalk/sim/env/policy_rollout.h).")
      .def(py::init(&make_policy), py::arg("layers"), py::arg("activation"), py::arg("obs_mean"),
           py::arg("obs_std"), py::arg("obs_clip"), py::arg("action_std"),
           "layers: [(weight [out, in], bias [out]), ...] as torch's nn.Linear holds them, the last one linear; "
           "obs_mean, obs_std: the frozen normalizer's float32 statistics (std = sqrt(var + eps)); "
           "action_std: exp(log_std).")
      .def_property_readonly("observation_size", &RolloutPolicy::observation_size)
      .def_property_readonly("action_size", &RolloutPolicy::action_size)
      .def(
          "mean",
          [](const RolloutPolicy& p, const py::handle& obs) {
            const FloatArray o = float_array(obs, {-1, p.observation_size()}, "observations", "(N, observation size)");
            py::array_t<float> out({o.shape(0), static_cast<py::ssize_t>(p.action_size())});
            std::vector<double> scratch = p.scratch();
            for (py::ssize_t i = 0; i < o.shape(0); ++i) {
              p.mean(o.data() + i * p.observation_size(), out.mutable_data() + i * p.action_size(), scratch);
            }
            return out;
          },
          py::arg("observations"), "The Gaussian's means [N, A] for raw observations [N, O].");

  auto cls = py::reinterpret_borrow<py::class_<PyBatchedEnv>>(m.attr("BatchedEnv"));
  cls.def(
      "rollout",
      [](PyBatchedEnv& e, const RolloutPolicy& policy, const py::handle& observations, const py::handle& noise) {
        const py::ssize_t n = e.env->num_envs(), O = kObservationSize, A = kActionSize;
        const FloatArray start = float_array(observations, {n, O}, "observations", "(num_envs, OBSERVATION_SIZE)");
        const FloatArray eps = float_array(noise, {-1, n, A}, "noise", "(steps, num_envs, ACTION_SIZE)");
        const py::ssize_t T = eps.shape(0);
        if (T < 1 || T > kMaxRolloutSteps) {
          throw py::value_error("noise: its first dimension (the rollout's steps) must be in [1, " +
                                std::to_string(kMaxRolloutSteps) + "], got " + std::to_string(T));
        }
        py::array_t<float> obs({T, n, O}), actions({T, n, A}), rewards({T, n}), next_obs({T, n, O}),
            episode_s({T, n}), last({n, O});
        py::array_t<bool> terminated({T, n}), truncated({T, n});
        py::array_t<std::int32_t> falls({T, n}), conquered({T, n});
        RolloutOutputs out{obs.mutable_data(),
                           actions.mutable_data(),
                           rewards.mutable_data(),
                           reinterpret_cast<std::uint8_t*>(terminated.mutable_data()),
                           reinterpret_cast<std::uint8_t*>(truncated.mutable_data()),
                           next_obs.mutable_data(),
                           falls.mutable_data(),
                           episode_s.mutable_data(),
                           conquered.mutable_data(),
                           last.mutable_data()};
        {
          py::gil_scoped_release release;
          run_policy_rollout(*e.env, policy, start.data(), eps.data(), static_cast<int>(T), out);
        }
        py::dict d;
        d["observations"] = obs;
        d["actions"] = actions;
        d["rewards"] = rewards;
        d["terminated"] = terminated;
        d["truncated"] = truncated;
        d["next_observations"] = next_obs;
        d["fall_reasons"] = falls;
        d["episode_seconds"] = episode_s;
        d["conquered"] = conquered;
        d["last_observations"] = last;
        return d;
      },
      py::arg("policy"), py::arg("observations"), py::arg("noise"),
      "T = noise.shape[0] steps of every env from `observations` (those of its last reset or step), acting "
      "with `policy` on the standard normals `noise` [T, N, ACTION_SIZE], in C++ with the GIL released and no "
      "barrier between steps. Returns a dict of new arrays: observations [T, N, O] (where each action was "
      "taken), actions [T, N, A] (unclipped; the env clips them), rewards, terminated, truncated, "
      "next_observations [T, N, O] (the final observation where an episode ended), fall_reasons, "
      "episode_seconds, conquered [T, N], last_observations [N, O]. Ended episodes are reset as in step().");
}

}  // namespace cpgwalk::bindings
