// Stand probe: an iCub URDF (collisions replaced by boxes, neck and wrists locked) in
// cpgwalk's own World (generic-model mode), servos holding a standing pose for 10 s.
// Reads: urdf, pose file (joint name, angle per line), base height; prints figures.
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include "cpgwalk/sim/world/world.h"
using namespace cpgwalk::sim;
int main(int argc, char** argv) {
  WorldConfig c;
  c.model_path = argv[1];
  c.coman = false;
  c.scenario = "a";
  const double kp = std::stod(argv[4]), kd = std::stod(argv[5]), kpa = std::stod(argv[6]), kda = std::stod(argv[7]);
  World w(c);
  MultiBodyRobot& r = w.robot();
  std::map<std::string, double> pose;
  std::ifstream pf(argv[2]);
  std::string n; double v;
  while (pf >> n >> v) pose[n] = v;
  const int nj = r.num_joints();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nj), kpv(nj), kdv(nj);
  for (int j = 0; j < nj; ++j) {
    const std::string& name = r.joint_names()[j];
    q[j] = pose.count(name) ? pose[name] : 0.0;
    const bool ankle = name.find("ankle") != std::string::npos;
    kpv[j] = ankle ? kpa : kp; kdv[j] = ankle ? kda : kd;
  }
  r.set_gains(kpv, kdv);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(0, 0, std::stod(argv[3]));
  r.reset(base, q);
  r.set_targets(q, Eigen::VectorXd::Zero(nj));
  const double dt = w.time_step_s();
  const int steps = static_cast<int>(std::lround(10.0 / dt));
  double z0 = 0, max_tilt = 0, min_z = 1e9, max_z = -1e9;
  Eigen::VectorXd max_tau = Eigen::VectorXd::Zero(nj);
  for (int i = 0; i < steps; ++i) {
    w.step(1);
    const Eigen::Isometry3d b = r.body_pose(0);
    const double z = b.translation().z();
    if (i == static_cast<int>(1.0 / dt)) z0 = z;
    if (i > static_cast<int>(1.0 / dt)) { min_z = std::min(min_z, z); max_z = std::max(max_z, z); }
    max_tilt = std::max(max_tilt, std::acos(std::clamp(b.linear()(2, 2), -1.0, 1.0)));
    if (i > static_cast<int>(1.0 / dt)) max_tau = max_tau.cwiseMax(r.joint_torques().cwiseAbs());
  }
  const Eigen::Isometry3d b = r.body_pose(0);
  const Eigen::Vector3d com = r.com_position();
  std::cout << "model " << argv[1] << " dt " << dt << " joints " << nj << " mass " << r.model().total_mass_kg() << "\n";
  std::cout << "base z at 1 s " << z0 << ", range after 1 s [" << min_z << ", " << max_z << "], final xy " << b.translation().head<2>().transpose()
            << ", max tilt " << max_tilt << " rad, COM " << com.transpose() << ", finite " << r.state_is_finite()
            << ", non-foot contact " << w.non_foot_contact() << "\n";
  for (int j = 0; j < nj; ++j) std::cout << "  " << r.joint_names()[j] << " q_target " << q[j] << " q " << r.joint_positions()[j] << " max|tau| " << max_tau[j] << " limit " << r.effort_limits_urdf()[j] << "\n";
}
