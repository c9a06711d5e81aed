// The contact prefilter (cell/sim/contact_prefilter.hpp) only skips pairs that cannot touch:
// over random poses of two shapes near contact it finds the contacts MuJoCo's own filter
// finds; and each phase's nominal task, run once with it and once without, ends in the same
// state at the same simulated time, with bit-identical poses and forces.
#include "cell/sim/contact_prefilter.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <string>

#include "cell/evaluation/in_process_cell.hpp"

using namespace cell;
using namespace cell::evaluation;

namespace {

// Two free bodies, one geom each, the second with a margin: every shape pair the cell uses.
mjModel* two_shapes(const std::string& geom1, const std::string& geom2) {
  const std::string path = ::testing::TempDir() + "prefilter_" + std::to_string(getpid()) + ".xml";
  std::ofstream(path) << "<mujoco><option gravity='0 0 0'/><worldbody>"
                      << "<body><freejoint/>" << geom1 << "</body>"
                      << "<body><freejoint/>" << geom2 << "</body></worldbody></mujoco>";
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  std::remove(path.c_str());
  EXPECT_NE(m, nullptr) << error;
  return m;
}

TEST(ContactPrefilterShapes, FindsEveryContactMuJoCoFindsOverRandomPoses) {
  const char* shapes[] = {"<geom type='box' size='0.005 0.004 0.002'/>",
                          "<geom type='box' size='0.0058 0.0025 0.03'/>",
                          "<geom type='capsule' size='0.001' fromto='0 0 -0.0075 0 0 0.0075'/>",
                          "<geom type='capsule' size='0.01' fromto='-0.05 0 0 0.05 0 0'/>",
                          "<geom type='cylinder' size='0.02 0.0025'/>",
                          "<geom type='sphere' size='0.0021'/>",
                          "<geom type='ellipsoid' size='0.004 0.002 0.006'/>"};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int contacts = 0;
  for (const char* a : shapes) {
    for (const char* b : shapes) {
      std::string with_margin(b);
      with_margin.insert(with_margin.size() - 2, " margin='0.001'");
      mjModel* m = two_shapes(a, with_margin);
      ASSERT_NE(m, nullptr);
      mjData* d = mj_makeData(m);
      for (int trial = 0; trial < 2000; ++trial) {
        // the second body within a few cm of the first, both turned at random
        for (int body = 0; body < 2; ++body) {
          mjtNum* q = d->qpos + 7 * body;
          for (int i = 0; i < 3; ++i) q[i] = body == 0 ? 0.0 : 0.03 * u(rng);
          for (int i = 3; i < 7; ++i) q[i] = u(rng);
          mju_normalize4(q + 3);
        }
        sim::use_contact_prefilter(false);
        mj_forward(m, d);
        const int expected = d->ncon;
        sim::use_contact_prefilter(true);
        mj_forward(m, d);
        ASSERT_EQ(d->ncon, expected) << a << " vs " << b << ", trial " << trial;
        contacts += expected > 0;
      }
      mj_deleteData(d);
      mj_deleteModel(m);
    }
  }
  EXPECT_GT(contacts, 1000) << "the poses must make contact often enough to test anything";
}

struct Case {
  const char* config;
  const char* strategy;
  std::optional<Pose> start;  ///< none: the initial joints are the start
};

TaskResult run(const Case& c, bool prefilter) {
  sim::use_contact_prefilter(prefilter);
  InProcessCell cell(std::string(CELL_CONFIG_DIR) + "/" + c.config);
  cell.reset(5);
  if (c.start) {
    const TaskResult move = cell.move_to(*c.start, 0.05);
    EXPECT_TRUE(move.succeeded()) << move.reason;
  }
  TaskResult r = cell.run_task(c.strategy, {}, 40.0);
  sim::use_contact_prefilter(true);
  return r;
}

class ContactPrefilter : public ::testing::TestWithParam<Case> {};

TEST_P(ContactPrefilter, GivesTheSameRunAsMuJoCosOwnFilter) {
  const TaskResult with = run(GetParam(), true), without = run(GetParam(), false);
  EXPECT_EQ(with.state, without.state) << with.reason << " / " << without.reason;
  EXPECT_EQ(with.reason, without.reason);
  EXPECT_EQ(with.time, without.time);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(with.final_pose(i), without.final_pose(i)) << "pose " << i;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(with.peak_force(i), without.peak_force(i)) << "peak force " << i;
    EXPECT_EQ(with.final_force(i), without.final_force(i)) << "final force " << i;
  }
  EXPECT_GT(with.peak_force.norm(), 1.0) << "the run must make contact to test anything";
  std::printf("%s %s: %.2f s simulated in %.2f s with the prefilter, %.2f s without\n", GetParam().config,
              GetParam().strategy, with.time, with.wall_time, without.wall_time);
}

INSTANTIATE_TEST_SUITE_P(EachPhase, ContactPrefilter,
                         ::testing::Values(Case{"cell-sim.yaml", "active-compliance", Pose(0.552, 0.001, 0.065, 0.0)},
                                           Case{"cell-sim-phase2.yaml", "c-surface", std::nullopt},
                                           Case{"cell-sim-phase3.yaml", "active-compliance",
                                                Pose(0.551, 0.0, 0.08, 0.0)},
                                           Case{"cell-sim-phase4.yaml", "screw", Pose(0.548, 0.0, 0.067, 0.0)}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           const std::string config = param_info.param.config;
                           return config == "cell-sim.yaml" ? std::string("Phase1")
                                                            : config.substr(9, 6).replace(0, 1, "P");
                         });

}  // namespace
