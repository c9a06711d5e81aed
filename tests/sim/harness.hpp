#pragma once
// Scene facts and fixtures of the phase-1 scene for the simulator's own tests. Runs of the
// strategies go through cell::evaluation::InProcessCell (the services' components).

#include <string>

#include "cell/kinematics/scara.hpp"
#include "cell/sim/cell_sim.hpp"

namespace cell::sim::harness {

// scene facts (deploy/scenes/phase1/scene.xml), base frame [m]
constexpr double kPinsX = 0.55;  ///< the pins' axis
constexpr double kPinsY = 0.0;
constexpr double kHeadTopZ = 0.0531;   ///< top of the pins' heads
constexpr double kSeatZ = 0.040;       ///< TCP (plug bottom) height when seated
constexpr double kToolLength = 0.120;  ///< flange to TCP

std::string scene_path();        ///< deploy/scenes/phase1/scene.xml
ScaraGeometry geometry();        ///< default SCARA with kToolLength
SimConfig default_sim_config();  ///< yawed, noisy, offset sensor; fixed seed

/// Rotation about z by `yaw` [rad].
Eigen::Matrix3d rot_z(double yaw);

}  // namespace cell::sim::harness
