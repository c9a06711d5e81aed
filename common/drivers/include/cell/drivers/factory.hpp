#pragma once
// Builds a driver from configuration: `driver: sim | netft` for the sensor (netft.hpp),
// `driver: sim | bcap` for the arm (bcap.hpp). Links every driver, the simulated ones (DDS)
// included: the services link this, a program that wants one real driver links cell::drivers.
// A build without the simulator (CELL_WITH_MUJOCO=OFF) has the real drivers only: there,
// `driver: sim` throws a ConfigError naming the field and saying so.

#include <memory>

#include "cell/drivers/drivers.hpp"

namespace cell::dds {
class Participant;
}

namespace cell::drivers {

/// What a driver may need from the service that owns it.
struct DriverContext {
  dds::Participant* participant = nullptr;  ///< for simulated devices reached over DDS
  const ScaraGeometry* robot = nullptr;     ///< the configured arm: an arm driver checks the controller's against it
};

/// Builds the sensor driver named by `section.driver`. @throw ConfigError, std::runtime_error
std::unique_ptr<ForceSensorDriver> make_force_sensor(const ConfigNode& section, const DriverContext& ctx);
/// Builds the arm driver named by `section.driver`. @throw ConfigError, std::runtime_error
std::unique_ptr<ArmDriver> make_arm(const ConfigNode& section, const DriverContext& ctx);

}  // namespace cell::drivers
