#include "cell/sim/device_emulators.hpp"

#include <arpa/inet.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cell/core/log.hpp"
#include "cell/core/periodic.hpp"
#include "cell/drivers/bcap_codec.hpp"
#include "cell/drivers/netft.hpp"

namespace cell::sim {
namespace bcap = cell::drivers::bcap;
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr uint32_t kControllerHandle = 1, kRobotHandle = 2, kVariableHandle = 100;
constexpr int32_t kENotFound = static_cast<int32_t>(0x80000204u);  // E_CAO_OBJECT_NOTFOUND (HResult.java)
constexpr int32_t kENotImpl = static_cast<int32_t>(0x80004001u);   // E_NOTIMPL (HResult.java)
const char* const kVariables[] = {"@ARM_LENGTH", "@SOFT_LIMIT_LOW", "@SOFT_LIMIT_HIGH"};

// J-type: degrees, J3 in mm, growing with q3 (up)
std::vector<double> to_wire(const Vec4& q) { return {q(0) * kDeg, q(1) * kDeg, q(2) * 1e3, q(3) * kDeg}; }
Vec4 from_wire(const std::vector<double>& j) { return Vec4(j[0] / kDeg, j[1] / kDeg, j[2] * 1e-3, j[3] / kDeg); }

std::string ipv4_or_fail(const ConfigNode& s, const char* what) {
  const std::string address = s.text_or("address", "127.0.0.1");
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1)
    s.fail("address",
           std::string("expected the IPv4 address the emulated ") + what + " listens on, got '" + address + "'");
  return address;
}

sockaddr_in endpoint(const std::string& address, uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, address.c_str(), &a.sin_addr);
  return a;
}

uint16_t bound_port(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

void sleep_until(int64_t monotonic_deadline_ns) {
  const timespec t = from_ns(monotonic_deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

}  // namespace

BcapControllerConfig bcap_controller_config_from_config(const ConfigNode& sim_section, const ScaraGeometry& arm) {
  BcapControllerConfig c;
  c.arm = arm;
  const ConfigNode s = sim_section.section("bcap");
  c.address = ipv4_or_fail(s, "controller");
  c.port = static_cast<uint16_t>(s.integer_or("port", bcap::kDefaultPort, 0, 65535));
  c.udp = s.text_or("transport", "tcp", {"tcp", "udp"}) == "udp";
  c.cycle = s.number_or("cycle", c.cycle, 0.001, 0.1);
  c.watchdog = s.number_or("watchdog", c.watchdog, 2 * c.cycle, 5.0);
  s.finish();
  return c;
}

NetFtConfig netft_config_from_config(const ConfigNode& sim_section) {
  NetFtConfig c;
  const ConfigNode s = sim_section.section("netft");
  c.address = ipv4_or_fail(s, "sensor");
  c.port = static_cast<uint16_t>(s.integer_or("port", drivers::netft::kDefaultPort, 0, 65535));
  c.counts_per_force = s.number_or("counts_per_force", c.counts_per_force, 1.0, 1e9);
  c.counts_per_torque = s.number_or("counts_per_torque", c.counts_per_torque, 1.0, 1e9);
  c.calibration_port =
      static_cast<uint16_t>(s.integer_or("calibration_port", drivers::netft::kCalibrationPort, 0, 65535));
  s.finish();
  return c;
}

BcapController::BcapController(const BcapControllerConfig& config, const Vec4& measured)
    : config_(config), measured_(measured), have_measured_(true) {
  listen_fd_ = socket(AF_INET, (config_.udp ? SOCK_DGRAM : SOCK_STREAM) | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error(std::string("b-CAP emulator: socket: ") + std::strerror(errno));
  const int on = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  const sockaddr_in a = endpoint(config_.address, config_.port);
  if (bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      (!config_.udp && listen(listen_fd_, 1) != 0)) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    throw std::runtime_error("b-CAP emulator: cannot listen on " + config_.address + ":" +
                             std::to_string(config_.port) + ": " + why);
  }
  port_ = bound_port(listen_fd_);
  thread_ = std::thread([this] { serve(); });
}

BcapController::~BcapController() {
  stopping_ = true;
  thread_.join();
  ::close(listen_fd_);
}

bool BcapController::exchange(const Vec4& measured, int64_t now_ns, Vec4& q_set, Vec4& qd_set) {
  std::lock_guard<std::mutex> lock(mutex_);
  measured_ = measured;
  have_measured_ = true;
  if (!active_) return false;
  const double alpha = std::min(1.0, std::max(0.0, double(now_ns - ramp_start_ns_) * 1e-9 / config_.cycle));
  q_set = ramp_from_ + alpha * (ramp_to_ - ramp_from_);
  qd_set = alpha < 1.0 ? Vec4((ramp_to_ - ramp_from_) / config_.cycle) : Vec4::Zero();
  return true;
}

// How a session receives its requests and sends its replies.
struct BcapController::Link {
  enum class Next { request, idle, closed };
  virtual ~Link() = default;
  /// Waits up to `timeout_ms` for a request. closed: the session ends (the client went away).
  virtual Next next(bcap::Packet& request, int timeout_ms) = 0;
  virtual bool send(const std::vector<uint8_t>& bytes) = 0;
};

// A TCP connection: a byte stream cut into packets; a malformed one closes it.
struct BcapController::TcpLink final : Link {
  explicit TcpLink(int fd_) : fd(fd_) {}
  int fd;
  bcap::StreamDecoder stream;
  Next next(bcap::Packet& request, int timeout_ms) override {
    std::string error;
    const bcap::StreamDecoder::Status st = stream.next(request, error);
    if (st == bcap::StreamDecoder::Status::packet) return Next::request;
    if (st == bcap::StreamDecoder::Status::malformed) {
      log_warn("b-CAP emulator: malformed request (" + error + "): connection closed");
      return Next::closed;
    }
    pollfd c{fd, POLLIN, 0};
    if (poll(&c, 1, timeout_ms) <= 0) return Next::idle;
    uint8_t buffer[4096];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) {
      log_info("b-CAP emulator: the client disconnected");
      return Next::closed;
    }
    stream.feed(buffer, static_cast<std::size_t>(n));
    return Next::idle;
  }
  bool send(const std::vector<uint8_t>& bytes) override {
    return ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
};

// UDP: a request per datagram, the reply to its sender. A sender other than the session's
// ends the session; its datagram opens the next one.
struct BcapController::UdpLink final : Link {
  explicit UdpLink(int fd_) : fd(fd_) {}
  int fd;
  sockaddr_in peer{};
  bool has_peer = false;
  std::vector<uint8_t> held;  // the first datagram of the next session
  sockaddr_in held_from{};
  Next next(bcap::Packet& request, int timeout_ms) override {
    std::vector<uint8_t> datagram;
    sockaddr_in from{};
    if (!held.empty()) {
      datagram.swap(held);
      from = held_from;
    } else {
      pollfd c{fd, POLLIN, 0};
      if (poll(&c, 1, timeout_ms) <= 0) return Next::idle;
      datagram.resize(65536);
      socklen_t len = sizeof from;
      const ssize_t n = recvfrom(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) return Next::idle;
      datagram.resize(static_cast<std::size_t>(n));
    }
    if (has_peer && (from.sin_addr.s_addr != peer.sin_addr.s_addr || from.sin_port != peer.sin_port)) {
      held.swap(datagram);
      held_from = from;
      has_peer = false;
      log_info("b-CAP emulator: a datagram from another client: a new session");
      return Next::closed;
    }
    if (!has_peer) log_info("b-CAP emulator: a client sent its first datagram");
    peer = from;
    has_peer = true;
    std::string error;
    if (bcap::decode(datagram.data(), datagram.size(), request, error)) return Next::request;
    log_warn("b-CAP emulator: malformed datagram (" + error + "): dropped");
    return Next::idle;
  }
  bool send(const std::vector<uint8_t>& bytes) override {
    return ::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer), sizeof peer) ==
           static_cast<ssize_t>(bytes.size());
  }
};

void BcapController::serve() {
  pthread_setname_np(pthread_self(), "bcap-emulator");
  if (config_.udp) {
    UdpLink link(listen_fd_);
    while (!stopping_) handle_session(link);
    return;
  }
  pollfd p{listen_fd_, POLLIN, 0};
  while (!stopping_) {
    if (poll(&p, 1, 50) <= 0) continue;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    const int on = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
    log_info("b-CAP emulator: a client connected");
    TcpLink link(fd);
    handle_session(link);
    ::close(fd);
  }
}

// One client at a time, as the cell's one driver is; its session ends with the connection
// (TCP) or when another client speaks (UDP).
void BcapController::handle_session(Link& link) {
  bcap::Packet request, reply;
  std::vector<uint8_t> out;
  bool taken = false, motor = false, slave = false;
  std::string variable;
  Vec4 last = Vec4::Zero();  // the last accepted set-point
  int64_t grid_ns = 0, last_move_ns = 0;
  const int64_t cycle_ns = static_cast<int64_t>(config_.cycle * 1e9);
  const ScaraGeometry& g = config_.arm;

  const auto measured = [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    return measured_;
  };
  const auto send_reply = [&](int32_t hr, std::vector<bcap::Variant> args) {
    reply.serial = request.serial;
    reply.reserved = 0;
    reply.id = hr;
    reply.args = std::move(args);
    bcap::encode(reply, out);
    return link.send(out);
  };
  const auto refuse = [&](uint32_t hr, const std::string& message) {
    ++refused_;
    log_warn("b-CAP emulator: slvMove refused, " + bcap::hresult_hex(static_cast<int32_t>(hr)) + " " + message +
             "; slave mode left, the arm held");
    slave = false;  // an RC8 leaves slave mode on an error
    return send_reply(static_cast<int32_t>(hr), {bcap::Variant::bstr(message)});
  };
  const auto end_session = [&] {
    if (slave) log_warn("b-CAP emulator: the client left slave mode by going away: the arm held");
  };

  for (;;) {
    if (stopping_) return end_session();
    if (slave && monotonic_ns() - last_move_ns > static_cast<int64_t>(config_.watchdog * 1e9)) {
      slave = false;
      log_warn("b-CAP emulator: no slvMove for " + std::to_string(int(config_.watchdog * 1e3)) +
               " ms in slave mode: slave mode left, the arm held");
    }
    const Link::Next next = link.next(request, 20);
    if (next == Link::Next::closed) return end_session();
    if (next == Link::Next::idle) continue;
    bool sent = true;
    const auto& a = request.args;
    const auto handle_is = [&](uint32_t h) { return !a.empty() && a[0].is_integer() && uint32_t(a[0].integer) == h; };
    switch (request.id) {
      case bcap::kControllerConnect:
        sent = send_reply(bcap::kOk, {bcap::Variant::ui4(kControllerHandle)});
        break;
      case bcap::kControllerGetRobot:
        sent = handle_is(kControllerHandle) ? send_reply(bcap::kOk, {bcap::Variant::ui4(kRobotHandle)})
                                            : send_reply(static_cast<int32_t>(bcap::kEHandle), {});
        break;
      case bcap::kControllerDisconnect:
      case bcap::kRobotRelease:
      case bcap::kVariableRelease:
        sent = send_reply(bcap::kOk, {});
        break;
      case bcap::kRobotGetVariable: {
        const std::string name = a.size() > 1 ? a[1].text : "";
        int index = -1;
        for (int i = 0; i < 3; ++i)
          if (name == kVariables[i]) index = i;
        sent = index < 0 ? send_reply(kENotFound, {bcap::Variant::bstr("no robot variable " + name)})
                         : send_reply(bcap::kOk, {bcap::Variant::ui4(kVariableHandle + uint32_t(index))});
        break;
      }
      case bcap::kVariableGetValue: {
        const int64_t index = a.empty() ? -1 : a[0].integer - kVariableHandle;
        if (index == 0)
          sent = send_reply(bcap::kOk, {bcap::Variant::r8_array({g.l1 * 1e3, g.l2 * 1e3})});
        else if (index == 1)
          sent = send_reply(bcap::kOk, {bcap::Variant::r8_array(to_wire(g.q_min))});
        else if (index == 2)
          sent = send_reply(bcap::kOk, {bcap::Variant::r8_array(to_wire(g.q_max))});
        else
          sent = send_reply(static_cast<int32_t>(bcap::kEHandle), {});
        break;
      }
      case bcap::kRobotExecute: {
        const std::string command = a.size() > 1 ? a[1].text : "";
        if (!handle_is(kRobotHandle)) {
          sent = send_reply(static_cast<int32_t>(bcap::kEHandle), {});
        } else if (command == "CurJnt") {
          sent = send_reply(bcap::kOk, {bcap::Variant::r8_array(to_wire(measured()))});
        } else if (command == "TakeArm") {
          taken = true;
          sent = send_reply(bcap::kOk, {});
        } else if (command == "GiveArm") {
          taken = false;
          sent = send_reply(bcap::kOk, {});
        } else if (command == "Motor") {
          const bool on = a.size() > 2 && ((!a[2].integers.empty() && a[2].integers[0] != 0) ||
                                           (a[2].is_integer() && a[2].integer != 0));
          motor = on;
          sent = send_reply(bcap::kOk, {});
        } else if (command == "slvChangeMode") {
          const int64_t mode = a.size() > 2 && a[2].is_integer() ? a[2].integer : -1;
          if (mode == bcap::kSlaveModeOff) {
            slave = false;
            sent = send_reply(bcap::kOk, {});
          } else if (mode == bcap::kSlaveModeJoint0 && taken && motor) {
            slave = true;
            {
              std::lock_guard<std::mutex> lock(mutex_);
              last = active_ ? ramp_to_ : measured_;
            }
            grid_ns = last_move_ns = monotonic_ns();
            sent = send_reply(bcap::kOk, {});
          } else {
            sent = send_reply(static_cast<int32_t>(bcap::kEInvalidArg),
                              {bcap::Variant::bstr(mode == bcap::kSlaveModeJoint0
                                                       ? "slvChangeMode needs TakeArm and Motor on first"
                                                       : "this controller emulates slave mode 0x002 only")});
          }
        } else if (command == "slvMove") {
          if (!slave) {
            ++refused_;  // counted before the reply, which a client may act on at once
            sent =
                send_reply(static_cast<int32_t>(bcap::kENotSlaveMode),
                           {bcap::Variant::bstr("slvMove command was executed while the slave mode was not selected")});
            break;
          }
          const std::vector<double>& j = a.size() > 2 ? a[2].reals : std::vector<double>{};
          bool finite = j.size() == 4;
          for (double v : j) finite = finite && std::isfinite(v);
          if (!finite) {
            sent = refuse(bcap::kEInvalidArg, "slvMove needs 4 finite J-type values");
            break;
          }
          const Vec4 q = from_wire(j);
          int beyond = -1, jump = -1;
          for (int i = 0; i < 4; ++i) {
            if (q(i) < g.q_min(i) - 1e-9 || q(i) > g.q_max(i) + 1e-9) beyond = i;
            if (std::abs(q(i) - last(i)) > g.qd_max(i) * config_.cycle * (1 + 1e-6) + 1e-12) jump = i;
          }
          if (beyond >= 0) {
            sent = refuse(bcap::kEInvalidArg, "J" + std::to_string(beyond + 1) + " command beyond the soft limit");
            break;
          }
          if (jump >= 0) {
            sent = refuse(bcap::kESpeedLimitOver, "J" + std::to_string(jump + 1) + " command speed limit over");
            break;
          }
          // mode 0: applied and answered at the next cycle of the controller's grid
          const int64_t now = monotonic_ns();
          const int64_t boundary = grid_ns + ((now - grid_ns) / cycle_ns + 1) * cycle_ns;
          sleep_until(boundary);
          Vec4 at_cycle;
          {
            std::lock_guard<std::mutex> lock(mutex_);
            if (active_) {
              const double alpha = std::min(1.0, double(boundary - ramp_start_ns_) * 1e-9 / config_.cycle);
              ramp_from_ = ramp_from_ + std::max(0.0, alpha) * (ramp_to_ - ramp_from_);
            } else {
              ramp_from_ = measured_;
            }
            ramp_to_ = q;
            ramp_start_ns_ = boundary;
            active_ = true;
            at_cycle = measured_;
          }
          last = q;
          last_move_ns = monotonic_ns();
          ++moves_;
          sent = send_reply(bcap::kOk, {bcap::Variant::r8_array(to_wire(at_cycle))});
        } else {
          sent = send_reply(static_cast<int32_t>(bcap::kEInvalidCmdName),
                            {bcap::Variant::bstr("the emulated controller has no command " + command)});
        }
        break;
      }
      default:
        sent = send_reply(kENotImpl, {});
        break;
    }
    if (!sent) {
      log_info("b-CAP emulator: the client went away");
      return end_session();
    }
  }
}

NetFt::NetFt(const NetFtConfig& config) : config_(config) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("Net F/T emulator: socket: ") + std::strerror(errno));
  const sockaddr_in a = endpoint(config_.address, config_.port);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("Net F/T emulator: cannot bind " + config_.address + ":" + std::to_string(config_.port) +
                             " (UDP): " + why);
  }
  port_ = bound_port(fd_);
  listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  const int on = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
  const sockaddr_in c = endpoint(config_.address, config_.calibration_port);
  if (listen_fd_ < 0 || bind(listen_fd_, reinterpret_cast<const sockaddr*>(&c), sizeof c) != 0 ||
      listen(listen_fd_, 4) != 0) {
    const std::string why = std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    ::close(fd_);
    throw std::runtime_error("Net F/T emulator: cannot listen on " + config_.address + ":" +
                             std::to_string(config_.calibration_port) + " (TCP, calibration): " + why);
  }
  calibration_port_ = bound_port(listen_fd_);
}

NetFt::~NetFt() {
  if (client_fd_ >= 0) ::close(client_fd_);
  ::close(listen_fd_);
  ::close(fd_);
}

// One client at a time, without blocking the simulator's tick: a request read when it is
// whole, answered, the connection closed.
void NetFt::serve_calibration() {
  if (client_fd_ < 0) client_fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
  if (client_fd_ < 0) return;
  uint8_t request[drivers::netft::kCalibrationRequestSize];
  const ssize_t n = recv(client_fd_, request, sizeof request, MSG_PEEK | MSG_DONTWAIT);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
  if (n == static_cast<ssize_t>(sizeof request) && request[0] == drivers::netft::kReadCalInfo) {
    drivers::netft::Calibration cal;
    cal.force_unit = 2;   // N
    cal.torque_unit = 3;  // N-m
    cal.counts_per_force = static_cast<uint32_t>(std::lround(config_.counts_per_force));
    cal.counts_per_torque = static_cast<uint32_t>(std::lround(config_.counts_per_torque));
    const auto answer = drivers::netft::encode_calibration(cal);
    (void)::send(client_fd_, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  } else if (n > 0 && n < static_cast<ssize_t>(sizeof request)) {
    return;  // the rest of the request is on its way
  }
  ::close(client_fd_);
  client_fd_ = -1;
}

void NetFt::publish(const RawReading& reading) {
  serve_calibration();
  uint8_t buffer[64];
  sockaddr_in from{};
  socklen_t len = sizeof from;
  for (;;) {
    const ssize_t n = recvfrom(fd_, buffer, sizeof buffer, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) break;
    uint16_t command = 0;
    uint32_t count = 0;
    if (!drivers::netft::decode_request(buffer, static_cast<std::size_t>(n), command, count)) continue;
    if (command == static_cast<uint16_t>(drivers::netft::Command::start_realtime_streaming)) {
      streaming_ = true;
      client_ = from;
      remaining_ = count;
      rdt_sequence_ = 0;
    } else if (command == static_cast<uint16_t>(drivers::netft::Command::stop_streaming)) {
      streaming_ = false;
    }
    len = sizeof from;
  }
  ++ft_sequence_;
  if (!streaming_) return;
  const auto counts = [](double value, double per_unit) {
    const double c = std::round(value * per_unit);
    return static_cast<int32_t>(std::min(std::max(c, double(std::numeric_limits<int32_t>::min())),
                                         double(std::numeric_limits<int32_t>::max())));
  };
  drivers::netft::Record r;
  r.rdt_sequence = ++rdt_sequence_;
  r.ft_sequence = ft_sequence_;
  r.status = 0;
  for (int i = 0; i < 3; ++i) {
    r.counts[i] = counts(reading.force(i), config_.counts_per_force);
    r.counts[3 + i] = counts(reading.torque(i), config_.counts_per_torque);
  }
  const auto bytes = drivers::netft::encode_record(r);
  sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&client_), sizeof client_);
  ++records_;
  if (remaining_ > 0 && --remaining_ == 0) streaming_ = false;
}

}  // namespace cell::sim
