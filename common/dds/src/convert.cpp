#include "cell/dds/convert.hpp"

namespace cell::dds {

namespace {
struct FaultBit {
  uint32_t msg_bit;
  uint32_t motion_bit;
};
constexpr FaultBit kFaultBits[] = {
    {msg::FAULT_COMMAND_TIMEOUT, motion::kFaultCommandTimeout},
    {msg::FAULT_INVALID_COMMAND, motion::kFaultInvalidCommand},
    {msg::FAULT_WORKSPACE, motion::kFaultWorkspace},
    {msg::FAULT_JOINT_LIMIT, motion::kFaultJointLimit},
    {msg::FAULT_DRIVER_STALE, motion::kFaultDriverStale},
    {msg::FAULT_STOP_REQUESTED, motion::kFaultStopRequested},
};
}  // namespace

void to_msg(const sensing::Processed& p, msg::Wrench& out) {
  for (int i = 0; i < 3; ++i) {
    out.force()[i] = p.wrench.force(i);
    out.torque()[i] = p.wrench.torque(i);
  }
  out.flags((p.saturated ? msg::WRENCH_SATURATED : 0u) | (p.tared ? 0u : msg::WRENCH_UNTARED));
}

void from_msg(const msg::Wrench& m, control::WrenchSample& out) {
  out.seq = m.header().seq();
  out.stamp_ns = m.header().stamp_ns();
  for (int i = 0; i < 3; ++i) {
    out.force(i) = m.force()[i];
    out.torque(i) = m.torque()[i];
  }
  out.stale = (m.flags() & msg::WRENCH_STALE) != 0;
  out.saturated = (m.flags() & msg::WRENCH_SATURATED) != 0;
  out.untared = (m.flags() & msg::WRENCH_UNTARED) != 0;
}

msg::MotionMode to_msg(motion::Mode m) {
  switch (m) {
    case motion::Mode::hold:
      return msg::MODE_HOLD;
    case motion::Mode::twist:
      return msg::MODE_TWIST;
    case motion::Mode::pose:
      return msg::MODE_POSE;
    case motion::Mode::stopped:
      return msg::MODE_STOPPED;
    case motion::Mode::fault:
      return msg::MODE_FAULT;
  }
  return msg::MODE_FAULT;
}

motion::Mode from_msg(msg::MotionMode m) {
  switch (m) {
    case msg::MODE_HOLD:
      return motion::Mode::hold;
    case msg::MODE_TWIST:
      return motion::Mode::twist;
    case msg::MODE_POSE:
      return motion::Mode::pose;
    case msg::MODE_STOPPED:
      return motion::Mode::stopped;
    case msg::MODE_FAULT:
      return motion::Mode::fault;
  }
  return motion::Mode::fault;  // a mode this build does not know: the arm is not to be trusted
}

uint32_t faults_to_msg(uint32_t motion_faults) {
  uint32_t bits = 0;
  for (const auto& b : kFaultBits)
    if (motion_faults & b.motion_bit) bits |= b.msg_bit;
  return bits;
}

uint32_t faults_from_msg(uint32_t msg_faults) {
  uint32_t bits = 0;
  for (const auto& b : kFaultBits)
    if (msg_faults & b.msg_bit) bits |= b.motion_bit;
  return bits;
}

void from_msg(const msg::RobotState& m, control::RobotSample& out) {
  for (int i = 0; i < 4; ++i) {
    out.pose(i) = m.pose()[i];
    out.target(i) = m.target()[i];
  }
  out.mode = from_msg(m.mode());
  out.faults = faults_from_msg(m.faults());
  out.fault_reason.assign(m.fault_reason().c_str());  // reuses the capacity: no allocation per sample
  out.last_command_seq = m.last_command_seq();
}

void to_msg(const control::Command& c, msg::MotionCommand& out) {
  out.kind(c.kind == control::CommandKind::twist  ? msg::COMMAND_TWIST
           : c.kind == control::CommandKind::pose ? msg::COMMAND_POSE
                                                  : msg::COMMAND_STOP);
  for (int i = 0; i < 4; ++i) {
    out.twist()[i] = c.twist(i);
    out.pose()[i] = c.pose(i);
  }
  out.speed_limit()[0] = c.linear_speed;
  out.speed_limit()[1] = c.angular_speed;
}

motion::ServoCommand from_msg(const msg::MotionCommand& c, uint64_t source) {
  motion::ServoCommand s;
  s.raw_kind = static_cast<int>(c.kind());  // for the servo's message naming a bad kind
  s.kind = c.kind() == msg::COMMAND_TWIST  ? motion::CommandKind::twist
           : c.kind() == msg::COMMAND_POSE ? motion::CommandKind::pose
           : c.kind() == msg::COMMAND_STOP ? motion::CommandKind::stop
                                           : motion::CommandKind::unknown;
  for (int i = 0; i < 4; ++i) {
    s.twist(i) = c.twist()[i];
    s.pose(i) = c.pose()[i];
  }
  s.linear_speed = c.speed_limit()[0];
  s.angular_speed = c.speed_limit()[1];
  s.seq = c.header().seq();
  s.answers_wrench_seq = c.answers_wrench_seq();
  s.stamp_ns = c.header().stamp_ns();
  s.source = source;
  return s;
}

control::TaskRequest from_msg(const msg::TaskRequest& m) {
  control::TaskRequest r;
  r.task_id = m.task_id();
  r.action = m.action() == msg::TASK_START   ? control::TaskAction::start
             : m.action() == msg::TASK_ABORT ? control::TaskAction::abort
             : m.action() == msg::TASK_QUERY ? control::TaskAction::query
                                             : control::TaskAction::unknown;
  r.strategy = m.strategy().to_string();
  for (const auto& p : m.parameters()) r.parameters.emplace_back(std::string(p.name()), p.value());
  return r;
}

msg::TaskState to_msg(control::TaskState s) {
  switch (s) {
    case control::TaskState::idle:
      return msg::TASK_IDLE;
    case control::TaskState::running:
      return msg::TASK_RUNNING;
    case control::TaskState::succeeded:
      return msg::TASK_SUCCEEDED;
    case control::TaskState::failed:
      return msg::TASK_FAILED;
    case control::TaskState::aborted:
      return msg::TASK_ABORTED;
    case control::TaskState::rejected:
      return msg::TASK_REJECTED;
  }
  return msg::TASK_FAILED;
}

control::TaskState from_msg(msg::TaskState s) {
  switch (s) {
    case msg::TASK_IDLE:
      return control::TaskState::idle;
    case msg::TASK_RUNNING:
      return control::TaskState::running;
    case msg::TASK_SUCCEEDED:
      return control::TaskState::succeeded;
    case msg::TASK_FAILED:
      return control::TaskState::failed;
    case msg::TASK_ABORTED:
      return control::TaskState::aborted;
    case msg::TASK_REJECTED:
      return control::TaskState::rejected;
  }
  return control::TaskState::failed;
}

void to_msg(const control::TaskStatus& s, msg::TaskStatus& out) {
  out.task_id(s.task_id);
  out.strategy(s.strategy);
  out.state(to_msg(s.state));
  out.reason(s.reason);
  out.elapsed(s.elapsed);
  for (int i = 0; i < 3; ++i) out.peak_force()[i] = s.peak_force(i);
  for (int i = 0; i < 4; ++i) {
    out.final_pose()[i] = s.final_pose(i);
    out.normal()[i] = s.estimate.normal(i);
    out.tangent()[i] = s.estimate.tangent(i);
  }
  out.contact(s.estimate.contact);
  out.force_error(s.estimate.force_error);
  out.torque_error(s.estimate.torque_error);
  out.ready(s.ready);
}

void to_msg(const control::ControlCycle& c, const control::TaskStatus& task, msg::ControlState& out) {
  out.header().seq(c.command_seq);
  out.task_id(task.task_id);
  out.strategy(task.strategy);
  out.wrench_seq(c.measurement.wrench_seq);
  out.compute_ns(c.compute_ns);
  for (int i = 0; i < 3; ++i) {
    out.force()[i] = c.measurement.force(i);
    out.torque()[i] = c.measurement.torque(i);
  }
  for (int i = 0; i < 4; ++i) {
    out.velocity()[i] = c.command.kind == control::CommandKind::twist ? c.command.twist(i) : 0.0;
    out.normal()[i] = c.estimate.normal(i);
    out.tangent()[i] = c.estimate.tangent(i);
  }
  out.has_estimate(c.has_estimate);
  out.contact(c.estimate.contact);
  out.force_error(c.estimate.force_error);
  out.torque_error(c.estimate.torque_error);
  out.cases(c.estimate.cases);
}

std::vector<learning::ControlPoint> control_points(const msg::ReferenceTrajectory& m) {
  std::vector<learning::ControlPoint> points;
  points.reserve(m.points().size());
  for (const auto& p : m.points()) {
    learning::ControlPoint c;
    c.t = p.t();
    for (int i = 0; i < 4; ++i) c.pose(i) = p.pose()[i];
    points.push_back(c);
  }
  return points;
}

void to_msg(const learning::ReferenceTrajectory& t, msg::ReferenceTrajectory& out) {
  out.degree(t.degree());
  out.points().clear();
  for (const auto& cp : t.control_points()) {
    msg::TrajectoryPoint p;
    p.t(cp.t);
    for (int i = 0; i < 4; ++i) p.pose()[i] = cp.pose(i);
    out.points().push_back(p);
  }
}

learning::RecordedSample recorded_sample(const msg::Wrench& w, const msg::RobotState& s, int64_t t0_ns) {
  learning::RecordedSample r;
  r.t = double(w.header().stamp_ns() - t0_ns) * 1e-9;
  for (int i = 0; i < 4; ++i) r.pose[i] = s.pose()[i];
  for (int i = 0; i < 3; ++i) {
    r.force[i] = w.force()[i];
    r.torque[i] = w.torque()[i];
  }
  return r;
}

}  // namespace cell::dds
