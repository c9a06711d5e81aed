// Every scene against the configuration that loads it: the arm of deploy/scenes/scara_arm.xml
// (included by every scene) has the joint limits of the configuration's robot section, and
// its TCP site is where cell::ScaraKinematics puts the TCP, for each cell configuration.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cell/core/config.hpp"
#include "cell/kinematics/scara.hpp"

using namespace cell;
namespace fs = std::filesystem;

namespace {

class EveryScene : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryScene, ItsArmIsTheConfiguredRobot) {
  const std::string config_path = std::string(CELL_CONFIG_DIR) + "/" + GetParam();
  // the robot section and the scene as the services read them (cell-sim's other keys, such
  // as a device emulator's, are not this test's)
  const ConfigNode root = load_cell_config(config_path);
  const ScaraGeometry robot = scara_geometry_from_config(root.section("robot"));
  const ConfigNode sim = root.section("sim");
  const std::string scene = (fs::path(sim.file_of("scene")).parent_path() / sim.text("scene")).lexically_normal();
  char error[1000] = "";
  mjModel* m = mj_loadXML(scene.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << scene << ": " << error;
  mjData* d = mj_makeData(m);
  const char* joints[4] = {"q1", "q2", "q3", "q4"};
  int adr[4];
  for (int i = 0; i < 4; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, joints[i]);
    ASSERT_GE(j, 0) << joints[i];
    adr[i] = m->jnt_qposadr[j];
    EXPECT_NEAR(m->jnt_range[2 * j], robot.q_min(i), 1e-9) << joints[i] << " lower limit";
    EXPECT_NEAR(m->jnt_range[2 * j + 1], robot.q_max(i), 1e-9) << joints[i] << " upper limit";
  }
  const int tcp = mj_name2id(m, mjOBJ_SITE, "tcp");
  ASSERT_GE(tcp, 0) << "no site 'tcp' in " << scene;
  const ScaraKinematics kin(robot);
  for (const Joints& q : {Joints(-0.7, 1.6, 0.2, 0.3), Joints(0.4, -1.0, 0.35, -2.0), Joints(1.2, 0.5, 0.05, 1.0)}) {
    mju_copy(d->qpos, m->qpos0, m->nq);  // the wrist's slides at rest
    for (int i = 0; i < 4; ++i) d->qpos[adr[i]] = q(i);
    mj_kinematics(m, d);
    const Pose p = kin.forward(q);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(d->site_xpos[3 * tcp + k], p(k), 1e-6) << "axis " << k << " at q " << q.transpose();
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

std::vector<std::string> cell_configurations() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(CELL_CONFIG_DIR)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("cell-sim", 0) == 0 && e.path().extension() == ".yaml") names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Configurations, EveryScene, ::testing::ValuesIn(cell_configurations()),
                         [](const auto& test_param) {
                           std::string n = test_param.param.substr(0, test_param.param.size() - 5);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
