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
// The service started on a variant of the example configuration: `base:` it, then the
// `overrides` (YAML, merged key by key as any variant file is; `~` unsets).
RunResult run_with(const std::string& service, const std::string& overrides) {
  const std::string dir = std::string(CELL_TEST_LOG_DIR) + "/config";
  std::filesystem::create_directories(dir);
  // one file per test: ctest runs the tests of one service side by side
  const std::string name = dir + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string path = name + ".yaml";
  std::ofstream(path) << "base: " << CELL_CONFIG_FILE << "\n" << overrides;
  const std::string out = name + ".out";
  const std::string cmd =
      std::string(CELL_SERVICES_DIR) + "/" + service + " --config " + path + " --domain 231 > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
}

TEST(ServiceConfig, SensorRejectsAnOutOfRangeRate) {
  const RunResult r = run_with("cell-sensor", "sensor:\n  rate_hz: 0\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensor.rate_hz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[1, 20000]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(".yaml"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SensorRejectsAnUnknownDriver) {
  const RunResult r = run_with("cell-sensor", "sensor:\n  driver: ati\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sensor.driver"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("one of sim"), std::string::npos) << r.output;
}

TEST(ServiceConfig, MotionRejectsAMisspeltKey) {
  const RunResult r = run_with("cell-motion", "motion:\n  command_timout: 0.15\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("motion.command_timout"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("command_timeout"), std::string::npos) << "the known keys listed: " << r.output;
}

TEST(ServiceConfig, MotionRejectsATimeoutShorterThanTwoPeriods) {
  const RunResult r = run_with("cell-motion", "motion:\n  command_timeout: 0.001\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("motion.command_timeout"), std::string::npos) << r.output;
}

TEST(ServiceConfig, ForceRejectsAnUnknownStrategyParameter) {
  const RunResult r =
      run_with("cell-force", "force:\n  strategies:\n    active-compliance:\n      gain_lateral: 0.002\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("force.strategies.active-compliance.gain_lateral"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("gain [0, 0.1] m/s/N"), std::string::npos) << "allowed names listed: " << r.output;
}

TEST(ServiceConfig, ForceRejectsAStrategyDefaultOutOfRange) {
  const RunResult r = run_with("cell-force", "force:\n  strategies:\n    guarded:\n      force: -5\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("force.strategies.guarded.force"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SimRejectsATimestepThatDoesNotDivideTheTick) {
  const RunResult r = run_with("cell-sim", "sim:\n  timestep: 0.0003\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sim.timestep"), std::string::npos) << r.output;
}

TEST(ServiceConfig, SimRejectsAMissingScene) {
  const RunResult r = run_with("cell-sim", "sim:\n  scene: ../scenes/nowhere.xml\n");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nowhere.xml"), std::string::npos) << r.output;
}

TEST(ServiceConfig, UnknownFlagIsRejected) {
  const int status = std::system((std::string(CELL_SERVICES_DIR) + "/cell-motion --speed 3 >/dev/null 2>&1").c_str());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
