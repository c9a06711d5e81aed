#pragma once
// Device interfaces of the cell. Control code only sees these interfaces, never which driver
// is behind them; cell/drivers/factory.hpp builds one from configuration. This library (the
// interfaces, netft, bcap) does not link DDS; the simulated drivers, which reach cell-sim
// over DDS, are in cell::sim_drivers.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "cell/core/config.hpp"
#include "cell/kinematics/scara.hpp"
#include "cell/sensing/wrench_pipeline.hpp"

namespace cell::drivers {

/// A raw reading as the device delivered it.
struct RawSample {
  uint64_t seq = 0;          ///< the device's own counter
  int64_t stamp_ns = 0;      ///< CLOCK_REALTIME at measurement (device clock if it has one)
  sensing::Reading reading;  ///< sensor frame, untared
};

/// A 6-axis force/torque sensor.
/// Lifecycle: constructed = connected and streaming (throws if it cannot be) ->
/// read() from one thread -> destroyed = streaming stopped, resources released.
class ForceSensorDriver {
 public:
  virtual ~ForceSensorDriver() = default;
  virtual std::string description() const = 0;
  /// Blocks until the next reading, at most `timeout`. False on timeout (no reading).
  /// Real-time safe: no allocation.
  virtual bool read(RawSample& out, std::chrono::nanoseconds timeout) = 0;
  /// A driver whose readings arrive on a thread of its own (a middleware's receiving
  /// thread) can instead hand each one to `on_reading` on that thread, saving the service
  /// a wake-up per reading. Returns false if this driver cannot (then use read()); after
  /// true, read() must not be called. `on_reading` must not block. Call once, before the
  /// first reading; the driver stops calling it when destroyed.
  virtual bool deliver_to(std::function<void(const RawSample&)> on_reading) {
    (void)on_reading;
    return false;
  }
};

struct ArmState {
  uint64_t seq = 0;
  int64_t stamp_ns = 0;
  Joints q = Joints::Zero();
  Joints qd = Joints::Zero();
};

/// The arm's joint servo: takes joint set-points, reports joint state.
/// Lifecycle: constructed = connected (throws if it cannot be) -> read_state()/write()
/// from the servo thread -> destroyed = connection closed (the arm's own controller holds
/// its last set-point or brakes, as the hardware does). A driver whose link to the arm
/// broke (an error from the controller, a lost or garbled reply) reports it through
/// failed() and delivers no state and takes no set-point from then on: it does not
/// reconnect by itself (a restart of the service does).
class ArmDriver {
 public:
  virtual ~ArmDriver() = default;
  virtual std::string description() const = 0;
  /// Non-blocking: true with the newest state received since the last call.
  virtual bool read_state(ArmState& out) = 0;
  /// Sends one set-point. False if it could not be sent.
  virtual bool write_setpoint(const Joints& q, const Joints& qd) = 0;
  /// True, with why in `reason`, once the link to the arm broke for good. Real-time safe
  /// while it has not (an atomic load); copies the reason once it has.
  virtual bool failed(std::string& reason) const {
    (void)reason;
    return false;
  }
};

}  // namespace cell::drivers
