#include "sim_drivers.hpp"

#include "cell/core/periodic.hpp"

namespace cell::drivers {

SimForceSensor::SimForceSensor(cell::dds::Participant& p) : reader_(p, topics::kSimRawWrench, qos::kStreamReader) {}

SimForceSensor::~SimForceSensor() { reader_.set_listener(nullptr); }

bool SimForceSensor::read(RawSample& out, std::chrono::nanoseconds timeout) {
  if (!reader_.take(sample_)) {
    if (!reader_.wait(timeout) || !reader_.take(sample_)) return false;
  }
  convert(out);
  return true;
}

bool SimForceSensor::deliver_to(std::function<void(const RawSample&)> on_reading) {
  on_reading_ = std::move(on_reading);
  reader_.set_listener(this);  // what came before goes with the next sample
  return true;
}

// Fast DDS's receiving thread: every reading, in order.
void SimForceSensor::on_data_available(eprosima::fastdds::dds::DataReader*) {
  while (reader_.take(sample_)) {
    convert(delivered_);
    on_reading_(delivered_);
  }
}

void SimForceSensor::convert(RawSample& out) const {
  out.seq = sample_.header().seq();
  out.stamp_ns = sample_.header().stamp_ns();
  for (int i = 0; i < 3; ++i) {
    out.reading.force(i) = sample_.force()[i];
    out.reading.torque(i) = sample_.torque()[i];
  }
}

SimArm::SimArm(cell::dds::Participant& p)
    : reader_(p, topics::kSimJointState, qos::kStreamReader),
      writer_(p, topics::kSimJointCommand, qos::kStreamWriter) {}

bool SimArm::read_state(ArmState& out) {
  if (reader_.take_latest(state_) == 0) return false;
  out.seq = state_.header().seq();
  out.stamp_ns = state_.header().stamp_ns();
  for (int i = 0; i < 4; ++i) {
    out.q(i) = state_.position()[i];
    out.qd(i) = state_.velocity()[i];
  }
  return true;
}

bool SimArm::write_setpoint(const Joints& q, const Joints& qd) {
  command_.header().seq(++seq_);
  command_.header().stamp_ns(realtime_ns());
  for (int i = 0; i < 4; ++i) {
    command_.position()[i] = q(i);
    command_.velocity()[i] = qd(i);
  }
  return writer_.write(command_);
}

}  // namespace cell::drivers
