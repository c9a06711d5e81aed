#pragma once
// Drivers for the simulated cell: cell-sim publishes exactly what the hardware would, on
// cell/sim/* topics, and these drivers read and write those topics.

#include "cell/dds/participant.hpp"
#include "cell/dds/topics.hpp"
#include "cell/drivers/drivers.hpp"
#include "cellPubSubTypes.h"

namespace cell::drivers {

class SimForceSensor final : public ForceSensorDriver, eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit SimForceSensor(cell::dds::Participant& p);
  ~SimForceSensor() override;
  std::string description() const override { return "sim (topic cell/sim/ft_raw)"; }
  bool read(RawSample& out, std::chrono::nanoseconds timeout) override;
  bool deliver_to(std::function<void(const RawSample&)> on_reading) override;

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader*) override;
  void convert(RawSample& out) const;

  msg::RawWrench sample_;
  RawSample delivered_;
  std::function<void(const RawSample&)> on_reading_;
  // last, so destroyed first: its deletion waits for a running callback, which uses the rest
  cell::dds::Reader<msg::RawWrenchPubSubType> reader_;
};

class SimArm final : public ArmDriver {
 public:
  explicit SimArm(cell::dds::Participant& p);
  std::string description() const override { return "sim (topics cell/sim/joint_state, cell/sim/joint_command)"; }
  bool read_state(ArmState& out) override;
  bool write_setpoint(const Joints& q, const Joints& qd) override;

 private:
  cell::dds::Reader<msg::JointStatePubSubType> reader_;
  cell::dds::Writer<msg::JointCommandPubSubType> writer_;
  msg::JointState state_;
  msg::JointCommand command_;
  uint64_t seq_ = 0;
};

}  // namespace cell::drivers
