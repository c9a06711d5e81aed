// cell-sensor: reads the force/torque sensor through the configured driver, tares it,
// filters it, rotates it into the robot base frame and publishes cell/sensor/wrench at
// the driver's rate. A stale or saturated sensor is flagged on every sample.

#include <cstdio>
#include <exception>

#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/core/periodic.hpp"
#include "cell/core/process.hpp"
#include "cell/dds/participant.hpp"
#include "cell/dds/topics.hpp"
#include "cell/drivers/drivers.hpp"
#include "cell/sensing/wrench_pipeline.hpp"
#include "cellPubSubTypes.h"

using namespace cell;

namespace {

const char* kUsage =
    "cell-sensor: force/torque acquisition of the cell\n"
    "usage: cell-sensor --config FILE [--domain N] [--profiles FILE]\n"
    "reads the 'sensor' section of the cell configuration";

int run(const ServiceArgs& args) {
  ConfigNode root = ConfigNode::load_file(args.config_path);
  ConfigNode section = root.section("sensor");
  const sensing::PipelineConfig pipeline_config = sensing::pipeline_config_from_config(section);
  const double stale_timeout = section.number("stale_timeout", 1e-3, 1.0);
  // before the participant, so that the DDS threads inherit the scheduling and affinity
  apply_realtime_or_throw(realtime_options_from_config(section));

  cell::dds::Participant participant(args.domain, "cell-sensor", args.profiles_path);
  drivers::DriverContext ctx{&participant};
  auto driver = drivers::make_force_sensor(section, ctx);
  section.finish();

  cell::dds::Writer<msg::WrenchPubSubType> wrench_writer(participant, topics::kWrench, qos::kStreamWriter);
  cell::dds::Reader<msg::SensorRequestPubSubType> requests(participant, topics::kSensorRequest, qos::kRequestReader);

  sensing::WrenchPipeline pipeline(pipeline_config);
  log_info("driver " + driver->description() + ", sensor yaw " +
           std::to_string(pipeline_config.sensor_yaw * 180.0 / M_PI) + " deg, taring over " +
           std::to_string(pipeline_config.tare_samples) + " samples");
  notify_ready("acquiring");

  msg::Wrench out;
  msg::SensorRequest request;
  drivers::RawSample raw;
  uint64_t seq = 0;
  bool stale = false, saturated_reported = false, was_tared = false;
  LogThrottle invalid_log(std::chrono::seconds(1)), write_failure_log(std::chrono::seconds(1));
  const auto timeout = std::chrono::nanoseconds(static_cast<int64_t>(stale_timeout * 1e9));

  while (!stop_requested()) {
    notify_watchdog();
    while (requests.take(request)) {
      if (request.tare()) {
        pipeline.request_tare();
        log_info("tare requested (request " + std::to_string(request.request_id()) + ")");
      }
    }
    uint32_t flags = 0;
    if (driver->read(raw, timeout)) {
      sensing::Processed p = pipeline.process(raw.reading);
      if (!p.valid) {
        if (invalid_log.allow()) log_warn("driver delivered a non-finite reading; dropped");
        continue;
      }
      if (stale) log_info("sensor readings are back");
      stale = false;
      if (p.saturated) flags |= msg::WRENCH_SATURATED;
      if (!p.tared) flags |= msg::WRENCH_UNTARED;
      if (p.saturated != saturated_reported) {
        p.saturated ? log_warn("sensor saturated") : log_info("sensor no longer saturated");
        saturated_reported = p.saturated;
      }
      if (p.tared && !was_tared) {
        const auto& b = pipeline.bias();
        char buf[200];
        std::snprintf(buf, sizeof buf, "tared: bias F = (%.2f, %.2f, %.2f) N, M = (%.3f, %.3f, %.3f) N*m",
                      b.force(0), b.force(1), b.force(2), b.torque(0), b.torque(1), b.torque(2));
        log_info(buf);
        notify_status("running");
      }
      was_tared = p.tared;
      out.header().stamp_ns(raw.stamp_ns);
      for (int i = 0; i < 3; ++i) {
        out.force()[i] = p.wrench.force(i);
        out.torque()[i] = p.wrench.torque(i);
      }
    } else {
      // No reading within the deadline: say so, with the last values, flagged stale.
      if (!stale) log_warn("no reading from the sensor for " + std::to_string(stale_timeout * 1e3) + " ms");
      stale = true;
      flags |= msg::WRENCH_STALE;
      out.header().stamp_ns(realtime_ns());
    }
    out.header().seq(++seq);
    out.flags(flags);
    if (!wrench_writer.write(out) && write_failure_log.allow())
      log_warn("writing cell/sensor/wrench failed (" + std::to_string(write_failure_log.suppressed()) +
               " more failures not logged)");
  }
  notify_stopping();
  log_info("stopping");
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return run_service(argc, argv, "cell-sensor", kUsage, run); }
