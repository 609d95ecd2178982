// Probe: what cpgwalk's own URDF loader says about an iCub URDF (read-only use of /work/main sources).
#include <iostream>
#include <fstream>
#include <sstream>
#include <regex>
#include "cpgwalk/sim/model/articulated_model.h"
using namespace cpgwalk::sim;
int main(int argc, char** argv) {
  std::ifstream in(argv[1]); std::stringstream b; b << in.rdbuf(); std::string xml = b.str();
  try { parse_urdf_string(xml, argv[1]); std::cout << "as-is: parsed\n"; }
  catch (const std::exception& e) { std::cout << "as-is: " << e.what() << "\n"; }
  // Replace every <mesh .../> collision by nothing (drop mesh collisions) to see the rest.
  std::string stripped = std::regex_replace(xml, std::regex("<collision>\\s*<origin[^>]*/>\\s*<geometry>\\s*<mesh[^>]*/>\\s*</geometry>\\s*</collision>"), "");
  stripped = std::regex_replace(stripped, std::regex("<axis xyz=\"0 0 0\"/>"), "");
  if (argc > 2) {  // lock joints named in argv[2..] by making them fixed
    for (int i = 2; i < argc; ++i)
      stripped = std::regex_replace(stripped, std::regex(std::string("<joint name=\"") + argv[i] + "\" type=\"revolute\">"), std::string("<joint name=\"") + argv[i] + "\" type=\"fixed\">");
  }
  try {
    UrdfModel u = parse_urdf_string(stripped, "stripped");
    ArticulatedModel m = build_articulated_model(u);
    std::cout << "stripped: links " << u.links.size() << " joints " << u.joints.size() << " bodies " << m.bodies.size()
              << " frames " << m.frames.size() << " mass " << m.total_mass_kg() << "\n";
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      const auto& bd = m.bodies[i];
      std::cout << i << " " << bd.name << " joint=" << bd.joint_name << " parent=" << bd.parent << " m=" << bd.mass_kg
                << " cols=" << bd.collisions.size() << " merged=" << bd.merged_links.size()
                << " Idiag=" << bd.inertia_about_com_kgm2.diagonal().transpose() << "\n";
    }
  } catch (const std::exception& e) { std::cout << "stripped: " << e.what() << "\n"; }
}
