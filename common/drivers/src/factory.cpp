#include <stdexcept>

#include "cell/drivers/bcap.hpp"
#include "cell/drivers/factory.hpp"
#include "cell/drivers/netft.hpp"
#include "sim_drivers.hpp"

namespace cell::drivers {

std::unique_ptr<ForceSensorDriver> make_force_sensor(const ConfigNode& section, const DriverContext& ctx) {
  const std::string driver = section.text("driver", {"sim", "netft"});
  if (driver == "netft") return std::make_unique<netft::Sensor>(netft::config_from_config(section));
  if (!ctx.participant) throw std::runtime_error("the sim force sensor driver needs a DDS participant");
  return std::make_unique<SimForceSensor>(*ctx.participant);
}

std::unique_ptr<ArmDriver> make_arm(const ConfigNode& section, const DriverContext& ctx) {
  const std::string driver = section.text("driver", {"sim", "bcap"});
  if (driver == "bcap") {
    if (!ctx.robot) throw std::runtime_error("the bcap arm driver needs the configured robot geometry");
    return std::make_unique<bcap::Arm>(bcap::config_from_config(section, *ctx.robot));
  }
  if (!ctx.participant) throw std::runtime_error("the sim arm driver needs a DDS participant");
  return std::make_unique<SimArm>(*ctx.participant);
}

}  // namespace cell::drivers
