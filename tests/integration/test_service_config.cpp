// Each service rejects a bad configuration at start-up with a message that names the file,
// the field and what is allowed, exits with code 2, and never gets to move anything.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct RunResult {
  int exit_code;
  std::string output;
};

/// Runs `service` with the example configuration where `from` is replaced by `to`.
RunResult run_with_edit(const std::string& service, const std::string& from, const std::string& to) {
  std::string config = read_file(CELL_CONFIG_FILE);
  const auto at = config.find(from);
  EXPECT_NE(at, std::string::npos) << "the example configuration no longer contains: " << from;
  if (at != std::string::npos) config.replace(at, from.size(), to);
  const std::string dir = std::string(CELL_TEST_LOG_DIR) + "/config";
  std::filesystem::create_directories(dir);
  // relative paths of the example (the scene) made absolute, so the copy works from here
  const std::string scenes = "../scenes/";
  const std::string abs_scenes = std::filesystem::path(CELL_CONFIG_FILE).parent_path().string() + "/../scenes/";
  for (auto p = config.find(scenes); p != std::string::npos; p = config.find(scenes, p + abs_scenes.size()))
    config.replace(p, scenes.size(), abs_scenes);
  // one file per test: ctest runs the tests of one service side by side
  const std::string name = dir + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = name + ".yaml";
  std::ofstream(path) << config;
  const std::string out = name + ".out";
  const std::string cmd = std::string(CELL_SERVICES_DIR) + "/" + service + " --config " + path + " --domain 231 > " +
                          out + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
}

TEST(ServiceConfig, SensorRejectsAnOutOfRangeRate) {
  const RunResult r = run_with_edit("cell-sensor", "rate_hz: 1000                      # the driver's rate",
                                    "rate_hz: 0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensor.rate_hz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[1, 20000]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(".yaml"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SensorRejectsAnUnknownDriver) {
  const RunResult r = run_with_edit("cell-sensor", "driver: sim                        # sim: reads",
                                    "driver: ati                        # sim: reads");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensor.driver"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("one of sim"), std::string::npos) << r.output;
}

TEST(ServiceConfig, MotionRejectsAMisspeltKey) {
  const RunResult r = run_with_edit("cell-motion", "command_timeout: 0.15", "command_timout: 0.15");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("motion.command_timeout"), std::string::npos) << r.output;  // the missing one
}

TEST(ServiceConfig, MotionRejectsATimeoutShorterThanTwoPeriods) {
  const RunResult r = run_with_edit("cell-motion", "command_timeout: 0.15", "command_timeout: 0.001");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("motion.command_timeout"), std::string::npos) << r.output;
}

TEST(ServiceConfig, ForceRejectsAnUnknownStrategyParameter) {
  const RunResult r = run_with_edit("cell-force", "      gain: 0.002", "      gain_lateral: 0.002");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("force.strategies.active-compliance.gain_lateral"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gain [0, 0.1] m/s/N"), std::string::npos) << "allowed names listed: " << r.output;
}

TEST(ServiceConfig, ForceRejectsAStrategyDefaultOutOfRange) {
  const RunResult r = run_with_edit("cell-force", "      force: 100", "      force: -5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("force.strategies.guarded.force"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SimRejectsATimestepThatDoesNotDivideTheTick) {
  const RunResult r = run_with_edit("cell-sim", "timestep: 0.00025", "timestep: 0.0003");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sim.timestep"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SimRejectsAMissingScene) {
  const RunResult r = run_with_edit("cell-sim", "scene: ../scenes/phase1/scene.xml", "scene: ../scenes/nowhere.xml");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nowhere.xml"), std::string::npos) << r.output;
}

TEST(ServiceConfig, UnknownFlagIsRejected) {
  const int status = std::system((std::string(CELL_SERVICES_DIR) + "/cell-motion --speed 3 >/dev/null 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
