// cell-motion: the SCARA's Cartesian servo. Takes twist or pose commands from
// cell/robot/command, runs the fixed-rate servo (inverse kinematics, joint and workspace
// limits, command timeout) and sends joint set-points through the configured arm driver.
// Publishes cell/robot/state every cycle.

#include <array>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <exception>

#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/core/periodic.hpp"
#include "cell/core/process.hpp"
#include "cell/dds/participant.hpp"
#include "cell/dds/topics.hpp"
#include "cell/drivers/drivers.hpp"
#include "cell/motion/cycle_pacer.hpp"
#include "cell/motion/servo.hpp"
#include "cellPubSubTypes.h"

using namespace cell;

namespace {

const char* kUsage =
    "cell-motion: Cartesian servo of the SCARA\n"
    "usage: cell-motion --config FILE [--domain N] [--profiles FILE]\n"
    "reads the 'robot' and 'motion' sections of the cell configuration";

msg::MotionMode to_msg(motion::Mode m) {
  switch (m) {
    case motion::Mode::hold: return msg::MODE_HOLD;
    case motion::Mode::twist: return msg::MODE_TWIST;
    case motion::Mode::pose: return msg::MODE_POSE;
    case motion::Mode::stopped: return msg::MODE_STOPPED;
    case motion::Mode::fault: return msg::MODE_FAULT;
  }
  return msg::MODE_FAULT;
}

motion::ServoCommand from_msg(const msg::MotionCommand& c) {
  motion::ServoCommand s;
  s.raw_kind = static_cast<int>(c.kind());
  s.kind = c.kind() == msg::COMMAND_TWIST  ? motion::CommandKind::twist
           : c.kind() == msg::COMMAND_POSE ? motion::CommandKind::pose
                                           : motion::CommandKind::stop;
  for (int i = 0; i < 4; ++i) {
    s.twist(i) = c.twist()[i];
    s.pose(i) = c.pose()[i];
  }
  s.linear_speed = c.speed_limit()[0];
  s.angular_speed = c.speed_limit()[1];
  s.seq = c.header().seq();
  s.answers_wrench_seq = c.answers_wrench_seq();
  return s;
}

// Fast DDS's thread hands the commands over to the servo loop here, so that the loop never
// waits inside the middleware: seen with Debian's Fast DDS 2.9.1, a reader's wait blocked for
// a second while a killed command writer was being removed — a second without servo cycles.
// A fixed ring (no allocation); when full, the oldest command is dropped (the newest wins).
class CommandMailbox : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    eprosima::fastdds::dds::SampleInfo info;
    const int64_t now = monotonic_ns();
    std::unique_lock<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&incoming_, &info) == cell::dds::kOk) {
      if (!info.valid_data) continue;
      newest_arrival_ns_ = now;
      ring_[(head_ + size_) % kCapacity] = incoming_;
      if (size_ < kCapacity) ++size_;
      else head_ = (head_ + 1) % kCapacity;
    }
    lock.unlock();
    ready_.notify_one();
  }
  /// Waits until a command that arrived after `after_ns` is there, or until `deadline_ns`
  /// (CLOCK_MONOTONIC). Returns when the newest waiting command arrived, -1 if none waits.
  int64_t wait_for_arrival_after(int64_t after_ns, int64_t deadline_ns) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(deadline_ns));
    ready_.wait_until(lock, deadline, [&] { return size_ > 0 && newest_arrival_ns_ > after_ns; });
    return size_ > 0 ? newest_arrival_ns_ : -1;
  }
  bool pop(msg::MotionCommand& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (size_ == 0) return false;
    out = ring_[head_];
    head_ = (head_ + 1) % kCapacity;
    --size_;
    return true;
  }

 private:
  static constexpr size_t kCapacity = 8;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::array<msg::MotionCommand, kCapacity> ring_;
  msg::MotionCommand incoming_;
  size_t head_ = 0, size_ = 0;
  int64_t newest_arrival_ns_ = -1;
};

int run(const ServiceArgs& args) {
  ConfigNode root = ConfigNode::load_file(args.config_path);
  ConfigNode robot = root.section("robot");
  ScaraKinematics kinematics(scara_geometry_from_config(robot));
  robot.finish();
  ConfigNode section = root.section("motion");
  const motion::ServoConfig servo_config = motion::servo_config_from_config(section);
  const motion::CyclePacerConfig pacer_config = motion::cycle_pacer_config_from_config(section, servo_config.period);
  // before the participant, so that the DDS threads inherit the scheduling and affinity
  apply_realtime_or_throw(realtime_options_from_config(section));

  cell::dds::Participant participant(args.domain, "cell-motion", args.profiles_path);
  drivers::DriverContext ctx{&participant};
  auto arm = drivers::make_arm(section, ctx);
  section.finish();

  CommandMailbox mailbox;
  cell::dds::Reader<msg::MotionCommandPubSubType> commands(participant, topics::kRobotCommand, qos::kCommandReader,
                                                           &mailbox);
  cell::dds::Writer<msg::RobotStatePubSubType> state_writer(participant, topics::kRobotState, qos::kStreamWriter);

  motion::Servo servo(kinematics, servo_config);
  log_info("driver " + arm->description() + ", servo at " + std::to_string(int(1.0 / servo_config.period)) +
           " Hz locked to the command stream's phase (window -" + std::to_string(pacer_config.early_ns / 1000) +
           "/+" + std::to_string(pacer_config.late_ns / 1000) + " us), command timeout " +
           std::to_string(servo_config.command_timeout * 1e3) + " ms");
  notify_ready("servoing");

  msg::MotionCommand command;
  msg::RobotState state;
  drivers::ArmState arm_state;
  uint64_t seq = 0;
  std::string last_reason;
  motion::Mode last_mode = servo.mode();
  // The servo cycles on a grid locked to the command stream's phase (CyclePacer): a command
  // on time is applied at its arrival, and the set-point stream's period stays within the
  // configured window, also without commands (holding, timeouts and the state stream).
  motion::CyclePacer pacer(pacer_config, monotonic_ns());

  while (!stop_requested()) {
    int64_t arrival = mailbox.wait_for_arrival_after(-1, pacer.closes_ns());
    while (arrival >= 0) {  // a command waits: until it is due, or a newer one is sooner
      const int64_t newer = mailbox.wait_for_arrival_after(arrival, pacer.due_ns(arrival));
      if (newer == arrival) break;
      arrival = newer;
    }
    notify_watchdog();
    const int64_t now = monotonic_ns();
    if (arm->read_state(arm_state)) servo.on_joint_state(arm_state.q, arm_state.qd, now);
    bool applied = false;
    while (mailbox.pop(command)) {
      servo.on_command(from_msg(command), now);
      applied = true;
    }
    const motion::SetPoint sp = servo.cycle(now);
    if (sp.valid) arm->write_setpoint(sp.q, sp.qd);

    state.header().seq(++seq);
    state.header().stamp_ns(realtime_ns());
    const Pose pose = servo.measured_pose();
    const Eigen::Vector4d twist = servo.measured_twist();
    for (int i = 0; i < 4; ++i) {
      state.joint_position()[i] = servo.measured_joints()(i);
      state.joint_velocity()[i] = servo.measured_joint_velocity()(i);
      state.pose()[i] = pose(i);
      state.twist()[i] = twist(i);
      state.target()[i] = servo.target()(i);
    }
    state.mode(to_msg(servo.mode()));
    state.faults(servo.faults());
    if (servo.reason() != last_reason || servo.mode() != last_mode) {
      if (!servo.reason().empty() && servo.reason() != last_reason) log_warn(servo.reason());
      last_reason = servo.reason();
      last_mode = servo.mode();
      state.fault_reason(last_reason.substr(0, 127));
    }
    state.last_command_seq(servo.last_command_seq());
    state.answered_wrench_seq(servo.answered_wrench_seq());
    if (servo.applied_new_command()) state.command_applied_ns(realtime_ns());
    state_writer.write(state);
    pacer.cycle_done(monotonic_ns(), !applied ? -1 : arrival >= 0 ? arrival : now);
  }
  notify_stopping();
  log_info("stopping (the arm holds its last set-point)");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_service(argc, argv, "cell-motion", kUsage, run); }
