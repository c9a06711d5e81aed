// The task rules are cell-force's, in the services and in the in-process cell of cell-eval
// alike (control::TaskRunner): the same request on the same stale wrench gets the same
// decision from the real cell-force over DDS and from the in-process cell.

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "cell/evaluation/in_process_cell.hpp"
#include "support/cell_processes.hpp"

using namespace cell;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

const cell::dds::TaskParameters kMove = {{"x", 0.55}, {"y", 0.0}, {"z", 0.068}, {"theta", 0.0}, {"speed", 0.02}};

TEST(SameRules, AStartOnAStaleWrenchIsRejectedAlikeOverDdsAndInOneProcess) {
  // over DDS: the simulated sensor falls silent, cell-sensor flags its samples stale
  fs::remove_all(test::test_log_dir());
  test::CellProcesses procs(CELL_SERVICES_DIR, CELL_CONFIG_FILE, test::test_log_dir());
  procs.start_all({"cell-sim", "cell-sensor", "cell-motion", "cell-force"});
  test::CellClient client(procs.domain());
  ASSERT_TRUE(client.wait_ready(30s)) << "cell not ready:" << client.not_ready();
  cell::dds::Writer<msg::SimFaultPubSubType> faults(client.participant(), topics::kSimFault, qos::kRequestWriter);
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (faults.matched() == 0 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  ASSERT_GT(faults.matched(), 0u) << "cell-sim does not read " << topics::kSimFault;
  msg::SimFault silent;
  silent.request_id(1);
  silent.kind(msg::SIM_FAULT_SENSOR_SILENT);
  ASSERT_TRUE(faults.write(silent));
  std::this_thread::sleep_for(500ms);  // well past the sensor's and cell-force's deadlines
  const msg::TaskStatus over_dds = client.wait_task(client.start_task("move", kMove), 30s);
  procs.stop_all();

  // in one process: the same configuration, the same fault, the same request
  evaluation::InProcessCell cell(CELL_CONFIG_FILE);
  cell.set_sensor_silent(true);
  cell.idle(0.5);
  control::NamedValues params;
  for (const auto& [name, value] : kMove) params.emplace_back(name, value);
  const evaluation::TaskResult in_process = cell.run_task("move", params, 30.0);

  EXPECT_EQ(over_dds.state(), msg::TASK_REJECTED) << over_dds.reason();
  EXPECT_EQ(in_process.state, evaluation::TaskState::rejected) << in_process.reason;
  EXPECT_EQ(over_dds.reason().to_string(), in_process.reason);
  EXPECT_EQ(in_process.reason, "no fresh wrench from cell-sensor; robot not moved");
  EXPECT_EQ(cell.last_command().kind, control::CommandKind::stop) << "the in-process robot was moved";
}

}  // namespace
