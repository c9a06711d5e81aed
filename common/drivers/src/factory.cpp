#include <stdexcept>

#include "cell/drivers/bcap.hpp"
#include "cell/drivers/factory.hpp"
#include "cell/drivers/netft.hpp"
#ifndef CELL_NO_SIM_DRIVERS
#include "sim_drivers.hpp"
#endif

namespace cell::drivers {

#ifdef CELL_NO_SIM_DRIVERS
namespace {
// a build without the simulator (CELL_WITH_MUJOCO=OFF): `driver: sim` is a configuration
// error, reported as an unknown driver is (file, field, what this build offers)
[[noreturn]] void no_simulator(const ConfigNode& section, const std::string& real) {
  section.fail("driver",
               "'sim' needs the simulator and this build has none (built with CELL_WITH_MUJOCO=OFF); "
               "this build's driver: " +
                   real);
}
}  // namespace
#endif

std::unique_ptr<ForceSensorDriver> make_force_sensor(const ConfigNode& section, const DriverContext& ctx) {
  const std::string driver = section.text("driver", {"sim", "netft"});
  if (driver == "netft") return std::make_unique<netft::Sensor>(netft::config_from_config(section));
#ifdef CELL_NO_SIM_DRIVERS
  (void)ctx;
  no_simulator(section, "netft");
#else
  if (!ctx.participant) throw std::runtime_error("the sim force sensor driver needs a DDS participant");
  return std::make_unique<SimForceSensor>(*ctx.participant);
#endif
}

std::unique_ptr<ArmDriver> make_arm(const ConfigNode& section, const DriverContext& ctx) {
  const std::string driver = section.text("driver", {"sim", "bcap"});
  if (driver == "bcap") {
    if (!ctx.robot) throw std::runtime_error("the bcap arm driver needs the configured robot geometry");
    return std::make_unique<bcap::Arm>(bcap::config_from_config(section, *ctx.robot));
  }
#ifdef CELL_NO_SIM_DRIVERS
  no_simulator(section, "bcap");
#else
  if (!ctx.participant) throw std::runtime_error("the sim arm driver needs a DDS participant");
  return std::make_unique<SimArm>(*ctx.participant);
#endif
}

}  // namespace cell::drivers
