// cell-calibrate: the sensor-frame calibration of section 2.2 on recorded contacts.
//
//   cell-calibrate --contacts FILE.csv [--json] [--tool-side X,Y] [--write-config CONFIG.yaml]
//
// FILE.csv has a header line `x,y,fx,fy`: the tool centre at each contact with the ruler
// [m, robot frame] and the force measured there [N, sensor frame]. Prints α, J, the angle
// between the ruler's normal and each corrected force, their mean and (population) standard
// deviation; with --json as exactly one JSON object on stdout. --tool-side names a point on
// the tool's side of the ruler [m, robot frame; default 0,0, the robot's base], which fixes
// the sign of the normal. --write-config sets sensor.sensor_yaw_deg in that file to α, only
// after the whole fit succeeded.
//
// Exit code: 0 done; 2 usage error or bad input (CSV row, contacts that cannot be fitted),
// nothing written; 1 the configuration could not be written.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "cell/calibration/sensor_frame.hpp"
#include "cell/core/config.hpp"

using namespace cell;
using namespace cell::calibration;

namespace {

const char* kUsage =
    "usage: cell-calibrate --contacts FILE.csv [--json] [--tool-side X,Y] "
    "[--write-config CONFIG.yaml]";

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "cell-calibrate: " << what << "\n" << kUsage << std::endl;
  std::exit(2);
}

bool parse_number(const std::string& text, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && errno == 0 &&
         std::isfinite(out);
}

struct Options {
  std::string contacts;
  std::string config;
  bool json = false;
  FitOptions fit;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << std::endl;
      std::exit(0);
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--contacts" && i + 1 < argc) {
      o.contacts = argv[++i];
    } else if (a == "--write-config" && i + 1 < argc) {
      o.config = argv[++i];
    } else if (a == "--tool-side" && i + 1 < argc) {
      const std::string v = argv[++i];
      const auto comma = v.find(',');
      double x = 0.0, y = 0.0;
      if (comma == std::string::npos || !parse_number(v.substr(0, comma), x) ||
          !parse_number(v.substr(comma + 1), y))
        usage_error("--tool-side: '" + v + "' is not X,Y (two finite numbers, m)");
      o.fit.tool_side = Eigen::Vector2d(x, y);
    } else {
      usage_error("unexpected argument '" + a + "'");
    }
  }
  if (o.contacts.empty()) usage_error("--contacts FILE.csv is required");
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  SensorFrameReport report;
  try {
    report = fit_sensor_frame(read_contacts_csv_file(o.contacts), o.fit);
  } catch (const CalibrationError& e) {
    std::cerr << "cell-calibrate: " << e.what() << "; nothing written" << std::endl;
    return 2;
  }
  if (o.json)
    std::cout << to_json(report) << std::endl;
  else
    std::cout << to_text(report) << std::flush;
  if (!o.config.empty()) {
    try {
      write_sensor_yaw(o.config, report.alpha_deg);
    } catch (const std::exception& e) {
      std::cerr << "cell-calibrate: " << e.what() << std::endl;
      return 1;
    }
    std::cerr << "cell-calibrate: " << o.config << ": sensor.sensor_yaw_deg set to "
              << report.alpha_deg << std::endl;
  }
  return 0;
}
