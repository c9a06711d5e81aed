#include "cell/core/process.hpp"

#include <systemd/sd-daemon.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/core/periodic.hpp"

namespace cell {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

int64_t watchdog_interval_ns() {
  static const int64_t interval = [] {
    uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) return int64_t(usec) * 1000 / 2;
    return int64_t(-1);
  }();
  return interval;
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(std::memory_order_relaxed); }
void request_stop() { g_stop.store(true); }

void notify_ready(const std::string& status) {
  sd_notify(0, ("READY=1\nSTATUS=" + status).c_str());
}

void notify_status(const std::string& status) { sd_notify(0, ("STATUS=" + status).c_str()); }

void notify_stopping() { sd_notify(0, "STOPPING=1"); }

void notify_watchdog() {
  static std::atomic<int64_t> last{0};
  int64_t interval = watchdog_interval_ns();
  if (interval <= 0) return;
  int64_t now = monotonic_ns();
  if (now - last.load(std::memory_order_relaxed) < interval) return;
  last.store(now, std::memory_order_relaxed);
  sd_notify(0, "WATCHDOG=1");
}

ServiceArgs parse_service_args(int argc, char** argv, const std::string& usage) {
  ServiceArgs args;
  if (const char* c = std::getenv("CELL_CONFIG")) args.config_path = c;
  if (const char* p = std::getenv("FASTDDS_DEFAULT_PROFILES_FILE")) args.profiles_path = p;
  std::string domain_text;
  if (const char* d = std::getenv("CELL_DOMAIN")) domain_text = d;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        args.extra_error = std::string(flag) + " needs a value";
        return "";
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << usage << std::endl;
      std::exit(0);
    } else if (a == "--config") {
      args.config_path = value("--config");
    } else if (a == "--domain") {
      domain_text = value("--domain");
    } else if (a == "--profiles") {
      args.profiles_path = value("--profiles");
    } else {
      args.extra_error = "unknown argument '" + a + "'; allowed: --config FILE, --domain N, --profiles FILE";
    }
    if (!args.extra_error.empty()) return args;
  }
  if (!domain_text.empty()) {
    char* end = nullptr;
    long d = std::strtol(domain_text.c_str(), &end, 10);
    if (end == domain_text.c_str() || *end != '\0' || d < 0 || d > 232) {
      args.extra_error = "domain id '" + domain_text + "' is not an integer in [0, 232]";
      return args;
    }
    args.domain = static_cast<int>(d);
  }
  if (args.config_path.empty()) args.extra_error = "no configuration: give --config FILE or set CELL_CONFIG";
  return args;
}

int run_service(int argc, char** argv, const std::string& name, const std::string& usage,
                const std::function<int(const ServiceArgs&)>& body) {
  log_set_component(name);
  install_stop_handlers();
  const ServiceArgs args = parse_service_args(argc, argv, usage);
  if (!args.extra_error.empty()) {
    log_error(args.extra_error);
    return 2;
  }
  try {
    return body(args);
  } catch (const ConfigError& e) {
    log_error(std::string("configuration: ") + e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    log_error(std::string("configuration: ") + e.what());
    return 2;
  } catch (const std::exception& e) {
    log_error(e.what());
    return 1;
  }
}

}  // namespace cell
