#pragma once
// The one place where the IDL types (idl/cell.idl) meet the domain types of the DDS-free
// libraries: enums and flag bits are mapped by name, never by ordinal. Bounded strings are cut
// to the IDL's bound by the generated fixed_string on assignment.

#include <cstdint>
#include <vector>

#include "cell.h"
#include "cell/control/task_runner.hpp"
#include "cell/learning/reference_trajectory.hpp"
#include "cell/learning/run_recording.hpp"
#include "cell/motion/servo.hpp"
#include "cell/sensing/wrench_pipeline.hpp"

namespace cell::dds {

// wrench
/// The processed wrench and its flags (saturated, untared) into `out`; header left to the caller.
void to_msg(const sensing::Processed& p, msg::Wrench& out);
/// Into `out`, reusing its storage (called for every sample).
void from_msg(const msg::Wrench& m, control::WrenchSample& out);

// robot state and commands
msg::MotionMode to_msg(motion::Mode m);
motion::Mode from_msg(msg::MotionMode m);
/// FAULT_* bits <-> motion::Fault bits; unknown bits are dropped.
uint32_t faults_to_msg(uint32_t motion_faults);
uint32_t faults_from_msg(uint32_t msg_faults);
/// Into `out`, reusing its storage (called for every sample).
void from_msg(const msg::RobotState& m, control::RobotSample& out);
/// The command's kind, twist, pose and speed limits into `out` (header left to the caller).
void to_msg(const control::Command& c, msg::MotionCommand& out);
/// `source`: the writer's id (writer_id), 0 if unknown.
motion::ServoCommand from_msg(const msg::MotionCommand& m, uint64_t source = 0);

// tasks
control::TaskRequest from_msg(const msg::TaskRequest& m);
msg::TaskState to_msg(control::TaskState s);
control::TaskState from_msg(msg::TaskState s);
/// Everything but the header (left to the caller).
void to_msg(const control::TaskStatus& s, msg::TaskStatus& out);

/// A control step: the task, the wrench it answered, the command's velocity, the estimate;
/// header.seq is the command's; the stamps are left to the caller.
void to_msg(const control::ControlCycle& c, const control::TaskStatus& task, msg::ControlState& out);

// learning
std::vector<learning::ControlPoint> control_points(const msg::ReferenceTrajectory& m);
/// The degree and control points (header and ids left to the caller).
void to_msg(const learning::ReferenceTrajectory& t, msg::ReferenceTrajectory& out);
/// A row of a run recording: the wrench with the robot's pose, t from `t0_ns` (the first
/// recorded wrench's stamp).
learning::RecordedSample recorded_sample(const msg::Wrench& w, const msg::RobotState& s, int64_t t0_ns);

}  // namespace cell::dds
