#pragma once
// The task life cycle of cell-force, DDS-free: what admits a request, what keeps a running
// task going and what ends it. cell-force feeds it from its topics; the in-process cell of
// cell-eval feeds it from the simulator. Both run this one copy of the rules.
//
// Rules:
// - A start is admitted only with a valid strategy and parameters, a fresh unflagged
//   measurement (within wrench_timeout), a fresh robot state (within state_timeout), and the
//   arm available (not in fault mode). Otherwise it is rejected and the robot is not moved.
//   One task at a time; a repeated start of the running or an ended task is answered with
//   its status, never run again.
// - Each measurement runs one control step: saturated sensor, stale robot state or a robot
//   fault raised by this task's commands fail the task; the force, torque and time limits
//   of TaskSupervisor apply; the strategy's command goes out, answering that sample.
// - Between measurements the robot holds still (zero twist after kHoldAfterNs without one),
//   and the task fails once the last measurement is older than wrench_timeout.
// - The runner itself not run for longer than wrench_timeout (the process stopped, or the
//   machine stalled) fails the task: the samples queued meanwhile are as old as the stall.
// - Every end sends stop (three times: the command topic is best effort), then reports.
// - A query for a task is answered with its status; the last kEndedKept ended tasks are kept.
//
// Times: `now_ns` is a monotonic clock of the caller's (the simulator's in cell-eval), used
// for freshness; a measurement's time is from the sensor's stamps. Not thread-safe: the
// caller serialises the calls.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

#include "cell/control/force_config.hpp"
#include "cell/control/strategy.hpp"
#include "cell/control/task_supervisor.hpp"
#include "cell/motion/servo.hpp"

namespace cell::control {

/// A sample of the force/torque sensor, as cell-sensor publishes it.
struct WrenchSample {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;  ///< when the reading was taken
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  bool stale = false;      ///< no reading came in time: a notice, not a measurement
  bool saturated = false;  ///< a channel beyond its range: a measurement of too much load
  bool untared = false;    ///< taken before the tare: not a measurement
  bool measurement() const { return !stale && !untared; }
  bool flagged() const { return stale || saturated || untared; }
};
/// The flags set, as words: "stale saturated untared" (empty when none).
std::string flags_text(const WrenchSample& w);

/// The robot's state, as cell-motion publishes it.
struct RobotSample {
  Pose pose = Pose::Zero();    ///< measured tool pose
  Pose target = Pose::Zero();  ///< the servo's target
  motion::Mode mode = motion::Mode::fault;
  uint32_t faults = 0;  ///< motion::Fault bits
  std::string fault_reason;
  uint64_t last_command_seq = 0;  ///< the latest command the servo took
};

enum class TaskAction { start, abort, query, unknown };

struct TaskRequest {
  uint32_t task_id = 0;
  TaskAction action = TaskAction::start;
  std::string strategy;
  NamedValues parameters;
};

enum class TaskState { idle, running, succeeded, failed, aborted, rejected };
const char* to_string(TaskState s);
inline bool is_final(TaskState s) { return s != TaskState::idle && s != TaskState::running; }

struct TaskStatus {
  uint32_t task_id = 0;
  std::string strategy;
  TaskState state = TaskState::idle;
  std::string reason;
  double elapsed = 0.0;  ///< [s] from the first measurement of the task to the latest
  Eigen::Vector3d peak_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d peak_torque = Eigen::Vector3d::Zero();
  ControlEstimate estimate;
  Pose final_pose = Pose::Zero();  ///< the robot's measured pose when published
  bool ready = false;              ///< a start would be admitted now
};

/// One control step, for those who record or publish it.
struct ControlCycle {
  const Measurement& measurement;
  const Command& command;
  uint64_t command_seq;
  bool has_estimate;
  const ControlEstimate& estimate;
  int64_t compute_ns;  ///< the strategy's step, wall clock
};

/// Where the runner's decisions go. Called from within the runner's methods.
class TaskRunnerOutput {
 public:
  virtual ~TaskRunnerOutput() = default;
  /// A command to the robot, numbered, answering the wrench sample `answers_wrench_seq`.
  virtual void send(const Command& c, uint64_t seq, uint64_t answers_wrench_seq) = 0;
  /// A task's status: the running task's, an answer to a request, a rejection.
  virtual void publish(const TaskStatus& s) = 0;
  virtual void cycle(const ControlCycle&) {}
  /// A start, an end or a rejection, for the log (rejections may come in floods).
  enum class Event { started, ended, rejected };
  virtual void event(Event, const std::string& text) { (void)text; }
};

class TaskRunner {
 public:
  static constexpr int64_t kHoldAfterNs = 3000000;       ///< without a measurement: hold still
  static constexpr int64_t kStatusPeriodNs = 100000000;  ///< the running task's status
  static constexpr size_t kEndedKept = 4096;             ///< ended tasks whose status is answered

  TaskRunner(const ForceConfig& config, TaskRunnerOutput& out);

  /// The robot's latest state (a newer one replaces it).
  void on_state(const RobotSample& s, int64_t now_ns);
  /// A wrench sample: a measurement runs the control step of the running task.
  void on_wrench(const WrenchSample& w, int64_t now_ns);
  void on_request(const TaskRequest& r, int64_t now_ns);
  /// The service's own loop, every few ms: holds still or fails a task without fresh
  /// data, publishes the running task's status and the readiness when it changes.
  void tick(int64_t now_ns);
  /// Ends the running task (aborted, `reason`), robot stopped. No-op when idle.
  void abort(const std::string& reason);
  void set_inputs(const StrategyInputs& inputs) { inputs_ = inputs; }

  bool running() const { return supervisor_ != nullptr; }
  /// Whether a start would be admitted now (apart from its strategy and parameters).
  bool ready(int64_t now_ns) const;
  /// Why a start would be rejected now; empty when ready.
  std::string not_ready(int64_t now_ns) const;
  const TaskStatus& status() const { return status_; }
  const RobotSample& robot() const { return state_; }
  uint64_t last_command_seq() const { return command_seq_; }

 private:
  bool wrench_fresh(int64_t now) const;
  bool state_fresh(int64_t now) const;
  bool stalled(int64_t now);
  bool robot_faulted() const;
  void start(const TaskRequest& r, int64_t now);
  void control_step(int64_t now);
  void hold_or_fail(int64_t now);
  void finish(TaskState state, const std::string& reason);
  void send(const Command& c, int64_t now);
  void publish_status(int64_t now);
  void answer(TaskStatus s, int64_t now);
  void reject(const TaskRequest& r, const std::string& why, int64_t now);
  Measurement measurement() const;

  ForceConfig config_;
  TaskRunnerOutput& out_;
  StrategyInputs inputs_;
  std::unique_ptr<TaskSupervisor> supervisor_;
  TaskStatus status_;
  std::deque<TaskStatus> ended_;  ///< newest first
  WrenchSample wrench_;           ///< the latest measurement
  WrenchSample incoming_;         ///< the latest sample, measurement or not
  RobotSample state_;
  Measurement measurement_;
  int64_t wrench_rx_ns_ = 0, state_rx_ns_ = 0, status_ns_ = 0, command_ns_ = 0, last_pass_ns_ = 0;
  int64_t start_stamp_ns_ = 0;
  int64_t now_ns_ = 0;  ///< the latest time any entry was called with
  uint64_t command_seq_ = 0, first_command_seq_ = 0;
};

}  // namespace cell::control
