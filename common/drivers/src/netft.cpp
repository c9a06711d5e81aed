#include "cell/drivers/netft.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "cell/core/periodic.hpp"

namespace cell::drivers::netft {
namespace {

uint32_t load_be32(const uint8_t* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

void store_be16(uint8_t* p, uint16_t v) {
  p[0] = uint8_t(v >> 8);
  p[1] = uint8_t(v);
}

void store_be32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (24 - 8 * i));
}

// ", N more not logged" when a throttle dropped messages since the last one
std::string suppressed_note(const LogThrottle& t) {
  return t.suppressed() ? " (" + std::to_string(t.suppressed()) + " more not logged)" : "";
}

std::string hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", v);
  return buf;
}

}  // namespace

std::array<uint8_t, kRequestSize> encode_request(Command command, uint32_t sample_count) {
  std::array<uint8_t, kRequestSize> out{};
  store_be16(out.data(), kRequestHeader);
  store_be16(out.data() + 2, static_cast<uint16_t>(command));
  store_be32(out.data() + 4, sample_count);
  return out;
}

bool decode_record(const uint8_t* data, std::size_t size, Record& out) {
  if (size != kRecordSize) return false;
  out.rdt_sequence = load_be32(data);
  out.ft_sequence = load_be32(data + 4);
  out.status = load_be32(data + 8);
  for (int i = 0; i < 6; ++i) out.counts[i] = static_cast<int32_t>(load_be32(data + 12 + 4 * i));
  return true;
}

Config config_from_config(const ConfigNode& sensor_section) {
  Config c;
  c.rate_hz = sensor_section.number("rate_hz", 1.0, 20000.0);
  const ConfigNode s = sensor_section.section("netft");
  c.address = s.text("address");
  if (c.address.empty()) s.fail("address", "expected the sensor's IPv4 address or host name, got an empty string");
  c.port = static_cast<uint16_t>(s.integer_or("port", kDefaultPort, 1, 65535));
  c.counts_per_force = s.number("counts_per_force", 1.0, 1e9);
  c.counts_per_torque = s.number("counts_per_torque", 1.0, 1e9);
  c.first_record_timeout = s.number_or("first_record_timeout", 1.0, 0.01, 60.0);
  s.finish();
  return c;
}

SequenceTracker::Verdict SequenceTracker::track(uint32_t rdt_sequence) {
  if (!started_) {
    started_ = true;
    last_ = rdt_sequence;
    sequence_ = rdt_sequence;
    return Verdict::first;
  }
  // modulo 2^32: a step of 1 is the next record; a "step" past half the range is a record
  // older than the newest, arriving late or twice
  const uint32_t step = rdt_sequence - last_;
  if (step == 0 || step > 0x80000000u) return Verdict::old;
  last_ = rdt_sequence;
  sequence_ += step;
  if (step == 1) return Verdict::next;
  lost_ += step - 1;
  return Verdict::after_gap;
}

Sensor::Sensor(const Config& config) : config_(config), endpoint_(config.address + ":" + std::to_string(config.port)) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int gai = getaddrinfo(config_.address.c_str(), std::to_string(config_.port).c_str(), &hints, &found);
  if (gai != 0) throw std::runtime_error("netft: cannot resolve " + endpoint_ + ": " + gai_strerror(gai));
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    freeaddrinfo(found);
    throw std::runtime_error(std::string("netft: socket: ") + std::strerror(errno));
  }
  // connected: datagrams from anywhere else are not ours, and the kernel drops them
  const int connected = connect(fd_, found->ai_addr, found->ai_addrlen);
  freeaddrinfo(found);
  const int on = 1;
  // the kernel's receive time stamps the reading: the moment it reached this host, not the
  // moment this thread was scheduled
  if (connected != 0 || setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("netft: cannot connect to " + endpoint_ + ": " + why);
  }
  send(Command::start_realtime_streaming);
  const auto first_timeout = static_cast<int64_t>(config_.first_record_timeout * 1e9);
  const int64_t deadline = monotonic_ns() + first_timeout;
  while (!have_pending_) {
    const int64_t left = deadline - monotonic_ns();
    if (left <= 0) {
      ::close(fd_);
      throw std::runtime_error("netft: no RDT record from " + endpoint_ + " within " +
                               std::to_string(config_.first_record_timeout) +
                               " s of the start request (is the sensor powered and reachable at that address, "
                               "on that port, and is no other client streaming from it?)");
    }
    have_pending_ = receive(pending_, left);
  }
}

Sensor::~Sensor() {
  stopping_ = true;
  if (receiver_.joinable()) receiver_.join();
  send(Command::stop_streaming);
  ::close(fd_);
}

std::string Sensor::description() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "netft (ATI RDT over UDP from %s, %.0f counts/N, %.0f counts/(N*m))",
                endpoint_.c_str(), config_.counts_per_force, config_.counts_per_torque);
  return buf;
}

void Sensor::send(Command command) {
  const auto request = encode_request(command, 0);  // 0 samples: stream until told to stop
  if (::send(fd_, request.data(), request.size(), 0) != static_cast<ssize_t>(request.size()) && error_log_.allow())
    log_error("netft: sending the request to " + endpoint_ + " failed: " + std::strerror(errno));
}

bool Sensor::read(RawSample& out, std::chrono::nanoseconds timeout) {
  if (have_pending_) {
    out = pending_;
    have_pending_ = false;
    ++delivered_;
    return true;
  }
  const int64_t deadline = monotonic_ns() + timeout.count();
  for (;;) {
    const int64_t left = deadline - monotonic_ns();
    if (left <= 0) return false;
    if (receive(out, left)) {
      ++delivered_;
      return true;
    }
  }
}

bool Sensor::deliver_to(std::function<void(const RawSample&)> on_reading) {
  on_reading_ = std::move(on_reading);
  receiver_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "netft-rx");
    RawSample sample;
    if (have_pending_) {
      have_pending_ = false;
      ++delivered_;
      on_reading_(pending_);
    }
    while (!stopping_) {
      // 50 ms at most: the destructor's stop is seen within that
      if (receive(sample, 50000000)) {
        ++delivered_;
        on_reading_(sample);
      }
    }
  });
  return true;
}

bool Sensor::receive(RawSample& out, int64_t timeout_ns) {
  pollfd pfd{fd_, POLLIN, 0};
  const int ms = static_cast<int>(std::max<int64_t>(1, (timeout_ns + 999999) / 1000000));
  const int ready = poll(&pfd, 1, ms);
  if (ready <= 0) return false;
  uint8_t buffer[64];  // larger than a record: a longer datagram is seen as too long
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  iovec iov{buffer, sizeof buffer};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT | MSG_TRUNC);
  if (n < 0) {
    // ECONNREFUSED: nothing listens at the address (an ICMP port unreachable came back)
    if (errno != EAGAIN && errno != EWOULDBLOCK && error_log_.allow())
      log_error("netft: receiving from " + endpoint_ + " failed: " + std::strerror(errno));
    return false;
  }
  int64_t stamp = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stamp = int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    }
  Record record;
  if (!decode_record(buffer, static_cast<std::size_t>(n), record)) {
    ++rejected_;
    if (size_log_.allow())
      log_warn("netft: a datagram of " + std::to_string(n) + " bytes from " + endpoint_ + " dropped: RDT records are " +
               std::to_string(kRecordSize) + " bytes" + suppressed_note(size_log_));
    return false;
  }
  if (record.status != 0) {
    ++rejected_;
    if (status_log_.allow())
      log_error("netft: the sensor reports status " + hex(record.status) + " (record " +
                std::to_string(record.rdt_sequence) + "): reading dropped; see the sensor's web page or manual for "
                "the bits" + suppressed_note(status_log_));
    return false;
  }
  const SequenceTracker::Verdict verdict = sequence_.track(record.rdt_sequence);
  if (verdict == SequenceTracker::Verdict::old) {
    ++rejected_;
    return false;
  }
  if (verdict == SequenceTracker::Verdict::after_gap) {
    lost_.store(sequence_.lost());
    if (gap_log_.allow())
      log_warn("netft: " + std::to_string(sequence_.lost()) + " records lost so far (the network dropped them)");
  }
  out.seq = sequence_.sequence();
  out.stamp_ns = stamp != 0 ? stamp : realtime_ns();
  for (int i = 0; i < 3; ++i) {
    out.reading.force(i) = record.counts[i] / config_.counts_per_force;
    out.reading.torque(i) = record.counts[3 + i] / config_.counts_per_torque;
  }
  check_rate(monotonic_ns());
  return true;
}

// Once, two seconds in: the filter is tuned for rate_hz, so a sensor set to another rate
// is worth a warning.
void Sensor::check_rate(int64_t now_ns) {
  if (rate_checked_) return;
  if (rate_window_count_++ == 0) {
    rate_window_start_ns_ = now_ns;
    return;
  }
  const double seconds = double(now_ns - rate_window_start_ns_) * 1e-9;
  if (seconds < 2.0) return;
  rate_checked_ = true;
  const double measured = double(rate_window_count_ - 1) / seconds;
  if (std::abs(measured - config_.rate_hz) > 0.05 * config_.rate_hz) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "netft: records arrive at %.0f Hz, sensor.rate_hz is %.0f: set the sensor's RDT output rate "
                  "(its web page) or rate_hz, the low-pass filter is tuned for rate_hz",
                  measured, config_.rate_hz);
    log_warn(buf);
  }
}

}  // namespace cell::drivers::netft
