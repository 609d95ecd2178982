// Scene snapshots of one env of a BatchedEnv, for replays: the description (every shape,
// read once) and frames (the poses of what moves), as dicts of numpy arrays. Added as
// methods of _core.BatchedEnv, so bind_env must run first.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind.h"
#include "bind_env.h"
#include "cpgwalk/sim/replay/scene_snapshot.h"

namespace cpgwalk::bindings {

using namespace cpgwalk::sim;

namespace {

py::dict description_dict(const SceneDescription& d) {
  py::list nodes, shapes;
  for (const SceneNode& n : d.nodes) {
    py::dict x;
    x["name"] = n.name;
    x["role"] = to_string(n.role);
    x["moving"] = n.moving;
    x["body"] = n.body;
    x["pose"] = Eigen::Matrix4d(n.pose.matrix());
    nodes.append(x);
  }
  for (const SceneShape& s : d.shapes) {
    py::dict x;
    x["id"] = s.id;
    x["type"] = to_string(s.type);
    x["node"] = s.node;
    x["pose_in_node"] = Eigen::Matrix4d(s.pose_in_node.matrix());
    x["half_extents"] = s.half_extents_m;
    x["colour"] = s.colour_rgba;
    if (s.type == SceneShapeType::kHeightfield) {
      x["nx"] = s.nx;
      x["ny"] = s.ny;
      x["vertices"] = s.vertices;
      x["triangles"] = s.triangles;
    }
    shapes.append(x);
  }
  py::dict out;
  out["scenario"] = d.scenario;
  out["nodes"] = nodes;
  out["shapes"] = shapes;
  out["moving_nodes"] = d.moving_nodes;
  return out;
}

py::dict frame_dict(const SceneFrame& f) {
  py::dict x;
  x["time_s"] = f.time_s;
  x["poses"] = f.poses;
  x["push_active"] = f.push_active;
  x["push_force_n"] = f.push_force_n;
  x["push_point_m"] = f.push_point_m;
  x["push_count"] = f.push_count;
  if (f.has_objective) x["objective"] = f.objective;
  return x;
}

}  // namespace

void bind_scene(py::module_& m) {
  auto cls = py::reinterpret_borrow<py::class_<PyBatchedEnv>>(m.attr("BatchedEnv"));
  cls.def(
         "scene_description",
         [](PyBatchedEnv& e, int i) { return description_dict(describe_scene(e.env_at(i).world())); },
         py::arg("i"),
         "Every collision shape of env i (robot bodies and terrain): {scenario, nodes: [{name, "
         "role, moving, body, pose 4x4}], shapes: [{id, type, node, pose_in_node 4x4, "
         "half_extents, colour rgba; heightfields also nx, ny, vertices, triangles}], "
         "moving_nodes}. Read it again after a reset with a seed (the world is rebuilt).")
      .def(
          "scene_frame",
          [](PyBatchedEnv& e, int i) { return frame_dict(capture_frame(e.env_at(i))); },
          py::arg("i"),
          "Poses of the moving nodes of env i, one row (x, y, z, qx, qy, qz, qw) per entry of "
          "moving_nodes, with time_s, push_active, push_force_n, push_point_m, push_count and "
          "objective (x, y, ground z, theta).");
}

}  // namespace cpgwalk::bindings
