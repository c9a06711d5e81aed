// Unit tests of cell/dds/convert.hpp: every enum value and flag bit crosses between the IDL
// types and the domain types by name, both ways, and what the wire may carry that this
// build does not know is refused, not guessed.

#include <gtest/gtest.h>

#include "cell/dds/convert.hpp"
#include "cell/dds/task_client.hpp"

namespace cell::dds {
namespace {

TEST(Convert, EveryRobotModeAndTaskStateRoundTrips) {
  for (auto m :
       {motion::Mode::hold, motion::Mode::twist, motion::Mode::pose, motion::Mode::stopped, motion::Mode::fault})
    EXPECT_EQ(from_msg(to_msg(m)), m) << motion::to_string(m);
  for (auto s : {control::TaskState::idle, control::TaskState::running, control::TaskState::succeeded,
                 control::TaskState::failed, control::TaskState::aborted, control::TaskState::rejected})
    EXPECT_EQ(from_msg(to_msg(s)), s) << control::to_string(s);
  EXPECT_EQ(to_msg(control::TaskState::rejected), msg::TASK_REJECTED);
  EXPECT_EQ(to_msg(motion::Mode::fault), msg::MODE_FAULT);
  // a mode from a newer peer: the arm is not to be trusted
  EXPECT_EQ(from_msg(static_cast<msg::MotionMode>(17)), motion::Mode::fault);
}

TEST(Convert, FaultBitsCrossByNameAndUnknownBitsAreDropped) {
  const uint32_t all = motion::kFaultCommandTimeout | motion::kFaultInvalidCommand | motion::kFaultWorkspace |
                       motion::kFaultJointLimit | motion::kFaultDriverStale | motion::kFaultStopRequested;
  EXPECT_EQ(faults_from_msg(faults_to_msg(all)), all);
  EXPECT_EQ(faults_to_msg(motion::kFaultDriverStale), msg::FAULT_DRIVER_STALE);
  EXPECT_EQ(faults_from_msg(msg::FAULT_WORKSPACE | 0x4000u), uint32_t(motion::kFaultWorkspace));
}

TEST(Convert, ACommandOfAnUnknownKindIsUnknownToTheServoWithItsWireValue) {
  control::Command c;
  c.kind = control::CommandKind::pose;
  c.pose = Pose(0.5, 0.1, 0.07, 0.2);
  c.linear_speed = 0.02;
  msg::MotionCommand m;
  to_msg(c, m);
  m.header().seq(9);
  m.answers_wrench_seq(41);
  motion::ServoCommand s = from_msg(m);
  EXPECT_EQ(s.kind, motion::CommandKind::pose);
  EXPECT_EQ(s.pose, c.pose);
  EXPECT_EQ(s.linear_speed, 0.02);
  EXPECT_EQ(s.seq, 9u);
  EXPECT_EQ(s.answers_wrench_seq, 41u);
  m.kind(static_cast<msg::CommandKind>(7));
  s = from_msg(m);
  EXPECT_EQ(s.kind, motion::CommandKind::unknown);
  EXPECT_EQ(s.raw_kind, 7);
}

TEST(Convert, WrenchFlagsAndTaskRequestsCrossIntact) {
  sensing::Processed p;
  p.wrench.force = Eigen::Vector3d(1, 2, 3);
  p.saturated = true;
  p.tared = false;
  msg::Wrench w;
  to_msg(p, w);
  EXPECT_EQ(w.flags(), msg::WRENCH_SATURATED | msg::WRENCH_UNTARED);
  control::WrenchSample sample;
  from_msg(w, sample);
  EXPECT_TRUE(sample.saturated && sample.untared && !sample.stale);
  EXPECT_FALSE(sample.measurement());
  EXPECT_EQ(sample.force, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(control::flags_text(sample), "saturated untared");

  msg::TaskRequest r = task_request(12, "c-surface", {{"force", 5.0}});
  control::TaskRequest d = from_msg(r);
  EXPECT_EQ(d.task_id, 12u);
  EXPECT_EQ(d.action, control::TaskAction::start);
  EXPECT_EQ(d.strategy, "c-surface");
  ASSERT_EQ(d.parameters.size(), 1u);
  EXPECT_EQ(d.parameters[0].first, "force");
  r.action(static_cast<msg::TaskAction>(9));
  EXPECT_EQ(from_msg(r).action, control::TaskAction::unknown);
}

TEST(Convert, AStatusLongerThanTheIdlBoundIsCutToIt) {
  control::TaskStatus s;
  s.strategy = std::string(40, 's');
  s.reason = std::string(400, 'r');
  s.state = control::TaskState::failed;
  msg::TaskStatus m;
  to_msg(s, m);
  EXPECT_EQ(m.strategy().size(), 32u);
  EXPECT_EQ(m.reason().size(), 256u);
  EXPECT_EQ(m.state(), msg::TASK_FAILED);
}

}  // namespace
}  // namespace cell::dds
