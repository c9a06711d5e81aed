#include "harness.hpp"

#include <cmath>

namespace cell::sim::harness {

std::string scene_path() { return std::string(CELL_SCENE_DIR) + "/phase1/scene.xml"; }

ScaraGeometry geometry() {
  ScaraGeometry g;
  g.tool_length = kToolLength;
  return g;
}

SimConfig default_sim_config() {
  SimConfig c;
  c.scene_path = scene_path();
  c.tick_period = 0.001;
  c.timestep = 0.00025;
  c.sensor_yaw = 30.0 * M_PI / 180.0;  // hidden mounting yaw
  c.force_noise = 0.05;
  c.torque_noise = 0.005;
  c.offset = {1.5, -2.0, 3.0, 0.05, -0.02, 0.01};
  c.seed = 42;
  return c;
}

Eigen::Matrix3d rot_z(double yaw) {
  Eigen::Matrix3d r;
  const double c = std::cos(yaw), s = std::sin(yaw);
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

}  // namespace cell::sim::harness
