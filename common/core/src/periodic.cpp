#include "cell/core/periodic.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace cell {
namespace {
constexpr int64_t kNsPerS = 1000000000LL;
int64_t to_ns(const timespec& t) { return int64_t(t.tv_sec) * kNsPerS + t.tv_nsec; }
timespec from_ns(int64_t ns) {
  timespec t;
  t.tv_sec = static_cast<time_t>(ns / kNsPerS);
  t.tv_nsec = static_cast<long>(ns % kNsPerS);
  return t;
}
}  // namespace

int64_t realtime_ns() {
  timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return to_ns(t);
}

int64_t monotonic_ns() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return to_ns(t);
}

PeriodicTimer::PeriodicTimer(int64_t period_ns) : period_ns_(period_ns > 0 ? period_ns : 1) {
  next_ = from_ns(monotonic_ns() + period_ns_);
}

void PeriodicTimer::wait() {
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
  }
  int64_t now = monotonic_ns();
  int64_t deadline = to_ns(next_);
  last_lateness_ns_ = now - deadline;
  ++cycles_;
  int64_t following = deadline + period_ns_;
  if (now > following) {
    ++overruns_;
    following = now + period_ns_;
  }
  next_ = from_ns(following);
}

std::string apply_realtime(const RealtimeOptions& options) {
  std::string errors;
  if (options.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    errors += std::string("mlockall failed: ") + std::strerror(errno) + "; ";
  if (options.fifo_priority > 0) {
    sched_param p{};
    p.sched_priority = options.fifo_priority;
    int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (rc != 0) errors += std::string("SCHED_FIFO failed: ") + std::strerror(rc) + "; ";
  }
  if (options.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options.cpu, &set);
    int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc != 0) errors += std::string("CPU affinity failed: ") + std::strerror(rc) + "; ";
  }
  return errors;
}

}  // namespace cell
