#include "cell/control/task_runner.hpp"

namespace cell::control {

std::string flags_text(const WrenchSample& w) {
  std::string t;
  if (w.stale) t += "stale ";
  if (w.saturated) t += "saturated ";
  if (w.untared) t += "untared ";
  if (!t.empty()) t.pop_back();
  return t;
}

const char* to_string(TaskState s) {
  switch (s) {
    case TaskState::idle:
      return "idle";
    case TaskState::running:
      return "running";
    case TaskState::succeeded:
      return "succeeded";
    case TaskState::failed:
      return "failed";
    case TaskState::aborted:
      return "aborted";
    case TaskState::rejected:
      return "rejected";
  }
  return "?";
}

TaskRunner::TaskRunner(const ForceConfig& config, TaskRunnerOutput& out) : config_(config), out_(out) {}

bool TaskRunner::wrench_fresh(int64_t now) const {
  return wrench_rx_ns_ != 0 && double(now - wrench_rx_ns_) * 1e-9 <= config_.wrench_timeout;
}
bool TaskRunner::state_fresh(int64_t now) const {
  return state_rx_ns_ != 0 && double(now - state_rx_ns_) * 1e-9 <= config_.state_timeout;
}

std::string TaskRunner::not_ready(int64_t now) const {
  if (!wrench_fresh(now)) return "no fresh wrench from cell-sensor; robot not moved";
  if (wrench_.flagged()) return "the sensor flags its samples (" + flags_text(wrench_) + ")";
  if (!state_fresh(now)) return "no fresh state from cell-motion; robot not moved";
  if (state_.mode == motion::Mode::fault) return "robot in fault: " + state_.fault_reason;
  return "";
}

bool TaskRunner::ready(int64_t now) const {
  return wrench_fresh(now) && !wrench_.flagged() && state_fresh(now) && state_.mode != motion::Mode::fault;
}

// The runner not run for longer than the wrench deadline: the robot has stopped on
// cell-motion's command timeout meanwhile, and what waits in the queues is as old as the
// stall. Checked first on each entry that can run the task.
bool TaskRunner::stalled(int64_t now) {
  const int64_t gap = last_pass_ns_ == 0 ? 0 : now - last_pass_ns_;
  last_pass_ns_ = now;
  if (!supervisor_ || double(gap) * 1e-9 <= config_.wrench_timeout) return false;
  finish(TaskState::failed, "cell-force was not run for " + std::to_string(gap / 1000000) + " ms (deadline " +
                                std::to_string(long(config_.wrench_timeout * 1e3)) + " ms); robot stopped");
  return true;
}

void TaskRunner::on_state(const RobotSample& s, int64_t now) {
  now_ns_ = now;
  state_ = s;
  state_rx_ns_ = now;
}

void TaskRunner::on_wrench(const WrenchSample& w, int64_t now) {
  now_ns_ = now;
  incoming_ = w;
  // no measurement: the task holds still as if none had come, and fails once the last good
  // one is older than the deadline
  if (!w.measurement()) return;
  if (stalled(now)) return;
  wrench_ = w;
  wrench_rx_ns_ = now;
  if (supervisor_) control_step(now);
}

void TaskRunner::tick(int64_t now) {
  now_ns_ = now;
  if (stalled(now)) return;
  if (supervisor_ && now - wrench_rx_ns_ > kHoldAfterNs) hold_or_fail(now);
  if (supervisor_ && now - status_ns_ > kStatusPeriodNs) publish_status(now);
  // readiness on the status topic as soon as it changes: operators wait for it
  if (ready(now) != status_.ready) publish_status(now);
}

void TaskRunner::on_request(const TaskRequest& r, int64_t now) {
  now_ns_ = now;
  switch (r.action) {
    case TaskAction::abort:
      if (supervisor_ && (r.task_id == 0 || r.task_id == status_.task_id))
        finish(TaskState::aborted, "aborted on request; robot stopped");
      return;
    case TaskAction::query:
      // asked when the client heard nothing of a task for a while (a final status can be
      // lost: the status topic keeps the latest sample only)
      if (r.task_id != 0 && r.task_id == status_.task_id) return publish_status(now);
      for (const auto& past : ended_)
        if (past.task_id == r.task_id) return answer(past, now);
      {
        TaskStatus s;
        s.task_id = r.task_id;
        s.state = TaskState::failed;
        s.reason = "unknown task: cell-force does not know task " + std::to_string(r.task_id) +
                   " (it was restarted during it, or the task is older than the last " + std::to_string(kEndedKept) +
                   "); the robot is not moving it";
        return answer(s, now);
      }
    case TaskAction::unknown:
      return reject(r, "unknown action (allowed: TASK_START, TASK_ABORT, TASK_QUERY)", now);
    case TaskAction::start:
      return start(r, now);
  }
}

void TaskRunner::start(const TaskRequest& r, int64_t now) {
  if (r.task_id == 0) return reject(r, "task_id must be non-zero", now);
  // a start of a task that ended is answered, never run again
  for (const auto& past : ended_)
    if (past.task_id == r.task_id) return answer(past, now);
  // the client sends a start again until it hears of the task: a repeat of the running
  // task is answered, not run
  if (r.task_id == status_.task_id) return publish_status(now);
  if (supervisor_) return reject(r, "busy with task " + std::to_string(status_.task_id) + "; abort it first", now);
  std::unique_ptr<Strategy> s;
  try {
    const auto it = config_.defaults.find(r.strategy);
    s = make_strategy(r.strategy, it == config_.defaults.end() ? NamedValues{} : it->second, r.parameters,
                      "task " + std::to_string(r.task_id) + " (" + r.strategy + ")", inputs_);
  } catch (const ParameterError& e) {
    return reject(r, e.what(), now);
  }
  const std::string why = not_ready(now);
  if (!why.empty()) return reject(r, why, now);

  supervisor_ = std::make_unique<TaskSupervisor>(std::move(s), config_.limits);
  start_stamp_ns_ = wrench_.stamp_ns;
  first_command_seq_ = command_seq_ + 1;
  status_ = TaskStatus{};
  status_.task_id = r.task_id;
  status_.strategy = r.strategy;
  status_.state = TaskState::running;
  supervisor_->start(measurement());
  out_.event(TaskRunnerOutput::Event::started, "task " + std::to_string(r.task_id) + " started: " + r.strategy);
  publish_status(now);
}

Measurement TaskRunner::measurement() const {
  Measurement m;
  m.time = double(wrench_.stamp_ns - start_stamp_ns_) * 1e-9;
  m.force = wrench_.force;
  m.torque = wrench_.torque;
  m.wrench_seq = wrench_.seq;
  m.pose = state_.pose;
  m.target = state_.target;
  return m;
}

bool TaskRunner::robot_faulted() const {
  constexpr uint32_t kRobotFaults = motion::kFaultCommandTimeout | motion::kFaultInvalidCommand |
                                    motion::kFaultWorkspace | motion::kFaultJointLimit | motion::kFaultDriverStale;
  // an arm whose driver failed applies no command of the task: that fault counts at once
  if (state_.mode == motion::Mode::fault && (state_.faults & motion::kFaultDriverStale)) return true;
  // other faults count once the servo has taken a command of this task (an earlier task's
  // stop or timeout is still in the state the task starts with)
  return state_.last_command_seq >= first_command_seq_ && (state_.faults & kRobotFaults);
}

void TaskRunner::control_step(int64_t now) {
  if (wrench_.saturated) return finish(TaskState::failed, "sensor saturated; robot stopped");
  if (!state_fresh(now)) return finish(TaskState::failed, "no robot state from cell-motion within the deadline");
  if (robot_faulted()) return finish(TaskState::failed, "robot stopped: " + state_.fault_reason);
  measurement_ = measurement();
  const auto t0 = std::chrono::steady_clock::now();
  const StepResult r = supervisor_->step(measurement_);
  const int64_t compute_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count();
  send(r.command, now);
  const bool has_estimate = supervisor_->strategy().estimate(status_.estimate);
  if (!has_estimate) status_.estimate = ControlEstimate{};
  out_.cycle(ControlCycle{measurement_, r.command, command_seq_, has_estimate, status_.estimate, compute_ns});
  if (r.outcome == Outcome::succeeded)
    finish(TaskState::succeeded, r.reason);
  else if (r.outcome == Outcome::failed)
    finish(TaskState::failed, r.reason);
}

// Between measurements the robot must not move blind, but a short gap (a late wake-up
// upstream) should not end the task: hold still, fail once the wrench is past its deadline.
void TaskRunner::hold_or_fail(int64_t now) {
  // a robot stopped by a fault is what to report first, also while no wrench comes (the
  // arm's controller and the sensor can fail together: cell-sim's emulators do)
  if (robot_faulted()) return finish(TaskState::failed, "robot stopped: " + state_.fault_reason);
  if (!wrench_fresh(now)) {
    const long age_ms = long((now - wrench_rx_ns_) / 1000000);
    return finish(TaskState::failed, "no fresh wrench from cell-sensor for " + std::to_string(age_ms) +
                                         " ms (deadline " + std::to_string(long(config_.wrench_timeout * 1e3)) +
                                         " ms; " +
                                         (incoming_.flagged() ? "samples flagged " + flags_text(incoming_)
                                                              : "no sample after seq " + std::to_string(wrench_.seq)) +
                                         "); robot stopped");
  }
  if (now - command_ns_ > kHoldAfterNs) send(Command::velocity(Eigen::Vector4d::Zero()), now);
}

void TaskRunner::send(const Command& c, int64_t now) {
  out_.send(c, ++command_seq_, wrench_.seq);
  command_ns_ = now;
}

void TaskRunner::abort(const std::string& reason) {
  if (supervisor_) finish(TaskState::aborted, reason);
}

void TaskRunner::finish(TaskState state, const std::string& reason) {
  // stop first, then report; more than once: the command topic is best effort
  for (int i = 0; i < 3; ++i) send(Command::stop(), now_ns_);
  status_.state = state;
  status_.reason = reason;
  publish_status(now_ns_);
  ended_.push_front(status_);
  if (ended_.size() > kEndedKept) ended_.pop_back();
  out_.event(TaskRunnerOutput::Event::ended,
             "task " + std::to_string(status_.task_id) + " " + to_string(state) + ": " + reason);
  supervisor_.reset();
}

void TaskRunner::publish_status(int64_t now) {
  if (supervisor_) {
    status_.elapsed = double(wrench_.stamp_ns - start_stamp_ns_) * 1e-9;
    status_.peak_force = supervisor_->peak_force();
    status_.peak_torque = supervisor_->peak_torque();
  }
  status_.final_pose = state_.pose;
  status_.ready = ready(now);
  out_.publish(status_);
  status_ns_ = now;
}

void TaskRunner::answer(TaskStatus s, int64_t now) {
  s.ready = ready(now);
  out_.publish(s);
  if (supervisor_) publish_status(now);  // the running task's status stays the latest
}

void TaskRunner::reject(const TaskRequest& r, const std::string& why, int64_t now) {
  out_.event(TaskRunnerOutput::Event::rejected, "task " + std::to_string(r.task_id) + " rejected: " + why);
  TaskStatus s;
  s.task_id = r.task_id;
  s.strategy = r.strategy;
  s.state = TaskState::rejected;
  s.reason = why;
  answer(s, now);
}

}  // namespace cell::control
