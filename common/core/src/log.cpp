#include "cell/core/log.hpp"

#include <sys/time.h>

#include <cstdlib>
#include <ctime>
#include <mutex>

namespace cell {
namespace {
std::mutex g_mutex;
std::string g_component = "cell";
LogLevel g_min = LogLevel::info;
bool journal() {
  static const bool under_journal = std::getenv("JOURNAL_STREAM") != nullptr;
  return under_journal;
}
const char* level_name(LogLevel l) {
  switch (l) {
    case LogLevel::debug:
      return "debug";
    case LogLevel::info:
      return "info";
    case LogLevel::warning:
      return "warning";
    case LogLevel::error:
      return "error";
  }
  return "?";
}
}  // namespace

void log_set_component(const std::string& name) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_component = name;
}

void log_set_min_level(LogLevel level) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_min = level;
}

void log_line(LogLevel level, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (static_cast<int>(level) > static_cast<int>(g_min)) return;
  if (journal()) {
    // journald stamps each line itself
    std::fprintf(stderr, "<%d>%s: %s\n", static_cast<int>(level), g_component.c_str(), message.c_str());
  } else {
    // A log file from several processes is read side by side: the wall-clock time to the
    // millisecond lines up what each one saw.
    timeval tv{};
    gettimeofday(&tv, nullptr);
    tm local{};
    localtime_r(&tv.tv_sec, &local);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &local);
    std::fprintf(stderr, "%s.%03ld %s [%s] %s\n", stamp, static_cast<long>(tv.tv_usec / 1000), g_component.c_str(),
                 level_name(level), message.c_str());
  }
  std::fflush(stderr);
}

std::string LogThrottle::note() const {
  return reported_suppressed_ ? " (" + std::to_string(reported_suppressed_) + " more not logged)" : "";
}

bool LogThrottle::allow() {
  auto now = std::chrono::steady_clock::now();
  if (last_.time_since_epoch().count() != 0 && now - last_ < period_) {
    ++suppressed_;
    return false;
  }
  last_ = now;
  reported_suppressed_ = suppressed_;
  suppressed_ = 0;
  return true;
}

}  // namespace cell
