// The cell seen and driven by a DDS implementation of another vendor: a Cyclone DDS peer
// (tests/interop/cyclone_peer.c, its types compiled by Cyclone's idlc from idl/cell.idl) on the
// cell's domain with the default one-host profile reads the wrench, the robot state and the
// task status (the values those of the cell's own reader), and its TaskRequest runs a Phase 1
// move to success, which the cell's own client sees end the same way.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "support/cell_processes.hpp"

using namespace cell;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct PeerRun {
  int exit_code = -1;
  std::string output;
};

// The peer, on the cell's domain, discovering over the loopback as the one-host profile does
// (unicast to the participant indices 0..31 of 127.0.0.1: the loopback has no multicast).
PeerRun cyclone_peer(int domain, const std::string& args) {
  const std::string dir = test::test_log_dir();
  fs::create_directories(dir);
  const std::string config = dir + "/cyclonedds.xml";
  std::ofstream(config)
      << "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery><Tracing><Verbosity>warning"
         "</Verbosity><OutputFile>"
      << dir << "/cyclonedds.log</OutputFile></Tracing></Domain></CycloneDDS>\n";
  const std::string cmd =
      "CYCLONEDDS_URI=file://" + config + " " + CELL_CYCLONE_PEER + " " + std::to_string(domain) + " " + args + " 2>&1";
  PeerRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// "topic a=1 b=2" lines: topic -> field -> value
std::map<std::string, std::map<std::string, std::string>> fields(const std::string& output) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string topic, word;
    words >> topic;
    while (words >> word) {
      const auto eq = word.find('=');
      if (eq != std::string::npos) out[topic][word.substr(0, eq)] = word.substr(eq + 1);
    }
  }
  return out;
}

using OtherVendor = test::CellTest;

TEST_F(OtherVendor, ACycloneDdsReaderReceivesTheWrenchTheRobotStateAndTheTaskStatus) {
  const PeerRun r = cyclone_peer(procs_->domain(), "read 15");
  ASSERT_EQ(r.exit_code, 0) << r.output << "\nCyclone's log: " << test::test_log_dir() << "/cyclonedds.log";
  const auto f = fields(r.output);
  const msg::RobotState ours = client_->latest_state();
  // the robot holds still at its start: the same pose as the cell's own reader sees
  ASSERT_TRUE(f.count("state")) << r.output;
  EXPECT_NEAR(std::stod(f.at("state").at("x")), ours.pose()[0], 1e-6) << r.output;
  EXPECT_NEAR(std::stod(f.at("state").at("y")), ours.pose()[1], 1e-6) << r.output;
  EXPECT_NEAR(std::stod(f.at("state").at("z")), ours.pose()[2], 1e-6) << r.output;
  EXPECT_EQ(std::stoi(f.at("state").at("mode")), static_cast<int>(msg::MODE_HOLD)) << r.output;
  // the tared wrench at rest: unflagged, near zero (the sensor's noise)
  ASSERT_TRUE(f.count("wrench")) << r.output;
  EXPECT_EQ(f.at("wrench").at("flags"), "0") << r.output;
  EXPECT_LT(std::abs(std::stod(f.at("wrench").at("fz"))), 1.0) << r.output;
  EXPECT_GT(std::stoull(f.at("wrench").at("seq")), 0u);
  // the status, as a late joiner gets it: idle and ready
  ASSERT_TRUE(f.count("status")) << r.output;
  EXPECT_EQ(f.at("status").at("state"), "IDLE") << r.output;
  EXPECT_EQ(f.at("status").at("ready"), "1") << r.output;
}

TEST_F(OtherVendor, ACycloneDdsWritersTaskRequestRunsAPhase1MoveToSuccess) {
  // 2 cm up from the start, at 20 mm/s
  const msg::RobotState start = client_->latest_state();
  const std::string goal = std::to_string(start.pose()[0]) + " " + std::to_string(start.pose()[1]) + " " +
                           std::to_string(start.pose()[2] + 0.02) + " " + std::to_string(start.pose()[3]);
  const PeerRun r = cyclone_peer(procs_->domain(), "move 9001 " + goal + " 40");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status id=9001 state=SUCCEEDED reason=reached the goal"), std::string::npos) << r.output;
  const msg::TaskStatus ours = client_->wait_task(9001, 10s);
  EXPECT_EQ(ours.state(), msg::TASK_SUCCEEDED) << ours.reason().to_string();
  EXPECT_NEAR(client_->latest_state().pose()[2], start.pose()[2] + 0.02, 5e-4);
}

}  // namespace
