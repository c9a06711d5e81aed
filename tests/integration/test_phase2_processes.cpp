// Phase 2 across the cell's processes over DDS, against the same strategy code run in one
// process (cell::evaluation::InProcessCell): from the same start both give the same outcome,
// and cell/control/state shows what the C-surface controller estimated on the wire.

#include <gtest/gtest.h>

#include <cmath>

#include "cell/evaluation/in_process_cell.hpp"
#include "support/cell_processes.hpp"

using namespace cell;
using namespace std::chrono_literals;

namespace {

const std::string kConfig = std::string(CELL_CONFIG_DIR) + "/cell-sim-phase2.yaml";

struct Outcome {
  msg::TaskState state;
  std::string reason;
  double x, y, theta;
  bool estimate_seen = false;  ///< a ControlState with contact and unit N, T was on the wire
};

Outcome over_dds(const std::string& strategy, const std::string& log_dir) {
  test::CellProcesses procs(CELL_SERVICES_DIR, kConfig, log_dir);
  procs.start_all({"cell-sim", "cell-sensor", "cell-motion", "cell-force"});
  test::CellClient client(procs.domain());
  EXPECT_TRUE(client.wait_ready(30s)) << client.not_ready();
  cell::dds::Reader<msg::ControlStatePubSubType> control(client.participant(), topics::kControlState,
                                                         qos::kStreamReader);
  const uint32_t id = client.start_task(strategy, {});
  Outcome o{};
  msg::ControlState cs;
  const msg::TaskStatus st = client.wait_task(id, 120s, [&](const msg::RobotState&) {
    while (control.take(cs)) {
      if (!cs.has_estimate() || !cs.contact()) continue;
      const double nx = std::hypot(cs.normal()[0], cs.normal()[1]), tx = std::hypot(cs.tangent()[0], cs.tangent()[1]);
      if (std::abs(nx - 1.0) < 1e-6 && (tx < 1e-9 || std::abs(tx - 1.0) < 1e-6)) o.estimate_seen = true;
    }
  });
  o.state = st.state();
  o.reason = st.reason().to_string();
  o.x = st.final_pose()[0];
  o.y = st.final_pose()[1];
  o.theta = st.final_pose()[3];
  procs.stop_all();
  return o;
}

evaluation::TaskResult in_process(const std::string& strategy) {
  evaluation::InProcessCell cell(kConfig);
  cell.reset(1);
  return cell.run_task(strategy, {}, 120.0);
}

std::string log_dir() { return test::test_log_dir(); }

TEST(Phase2Processes, CSurfaceInsertsTheFilterOverDdsAsInOneProcess) {
  const Outcome dds = over_dds("c-surface", log_dir());
  const evaluation::TaskResult local = in_process("c-surface");
  ASSERT_TRUE(local.succeeded()) << local.reason;
  ASSERT_EQ(dds.state, msg::TASK_SUCCEEDED) << dds.reason;
  EXPECT_NE(dds.reason.find("front"), std::string::npos) << dds.reason;
  // the same end, within what timing on the wire changes (a few mm, a few degrees)
  EXPECT_NEAR(dds.x, local.final_pose(0), 0.005);
  EXPECT_NEAR(dds.y, local.final_pose(1), 0.005);
  EXPECT_NEAR(dds.theta, local.final_pose(3), 0.06);
  EXPECT_GT(dds.theta, 0.1) << "the filter turned through the bend";
  EXPECT_TRUE(dds.estimate_seen) << "no C-surface estimate (contact, unit N and T) on cell/control/state";
}

TEST(Phase2Processes, ToolFrameHybridFailsOverDdsAsInOneProcess) {
  const Outcome dds = over_dds("hybrid-tool", log_dir());
  const evaluation::TaskResult local = in_process("hybrid-tool");
  EXPECT_EQ(local.state, evaluation::TaskState::failed) << local.reason;
  EXPECT_EQ(dds.state, msg::TASK_FAILED) << dds.reason;
}

}  // namespace
