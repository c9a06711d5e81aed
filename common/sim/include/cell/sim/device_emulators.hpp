#pragma once
// The real devices' protocols spoken by the simulated cell, so that the real drivers run
// against it (STYLE: "a simulator that speaks exactly the hardware's messages"), DDS-free:
//
// BcapController: a DENSO RC8 in b-CAP slave mode over TCP or UDP (`transport`), the subset
// the bcap driver uses
// (drivers/bcap.hpp): Controller_Connect/GetRobot/Disconnect, Robot_GetVariable with the
// arm's lengths and soft limits, Variable_GetValue/Release, Robot_Release, Robot_Execute
// CurJnt, TakeArm, GiveArm, Motor, slvChangeMode (0 and 0x002) and slvMove. slvMove is
// answered at the controller's next cycle (mode 0) with the joints measured then; the
// set-point is checked as the controller does: a value not finite or outside the soft limits
// is refused (E_INVALIDARG), a jump larger than the joint speed allows in one cycle is refused
// with 0x84201482 "command speed limit over", slvMove outside slave mode with 0x83500121;
// after a refused set-point the controller leaves slave mode and holds the arm, as an RC8
// does on an error. A client that goes silent in slave mode for `watchdog` or disconnects:
// slave mode left, the arm held. Over UDP one request per datagram, answered to its sender;
// a malformed datagram is dropped; a datagram from another sender than the session's starts a
// new session (as a new TCP connection would). Between two cycles the set-point is ramped linearly, as the
// controller's own interpolation does, so the arm's servo sees a smooth command.
//
// NetFt: an ATI Net F/T's RDT stream over UDP (drivers/netft.hpp): a start request streams
// one record per reading to its sender (the sample count honoured, 0 = forever), a stop
// request ends it; the RDT sequence starts at 1 with each stream, the F/T sequence counts
// every reading; counts = value * counts per unit (clamped to 32 bits), status 0. Its TCP
// calibration interface answers READCALINFO with the counts per N and per N-m.

#include <netinet/in.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "cell/core/config.hpp"
#include "cell/kinematics/scara.hpp"
#include "cell/sim/cell_sim.hpp"

namespace cell::sim {

struct BcapControllerConfig {
  std::string address = "127.0.0.1";
  uint16_t port = 5007;
  bool udp = false;       ///< transport: UDP datagrams, else a TCP stream
  double cycle = 0.008;   ///< [s] the slave mode's cycle
  double watchdog = 0.1;  ///< [s] slave mode without a slvMove for this long: left, arm held
  ScaraGeometry arm;      ///< the controller's parameters: lengths, soft limits, joint speeds
};

/// The `bcap:` subsection of the sim section; `arm` from the robot section. @throw ConfigError
BcapControllerConfig bcap_controller_config_from_config(const ConfigNode& sim_section, const ScaraGeometry& arm);

class BcapController {
 public:
  /// Listens on address:port, the arm measured at `measured` until the first exchange() (a
  /// client connecting before the simulator's first tick must read where the arm is, not
  /// zeros: the driver's servo would drag the arm there). @throw std::runtime_error if it cannot.
  BcapController(const BcapControllerConfig& config, const Vec4& measured);
  ~BcapController();
  BcapController(const BcapController&) = delete;
  BcapController& operator=(const BcapController&) = delete;

  uint16_t port() const { return port_; }
  /// The simulator's thread, every tick: the arm's measured joints in; the set-point to apply
  /// now out. False while no client holds the arm in slave mode and nothing is to be applied
  /// (the simulator then holds its previous set-point).
  bool exchange(const Vec4& measured, int64_t now_ns, Vec4& q_set, Vec4& qd_set);
  uint64_t moves() const { return moves_.load(); }      ///< slvMove accepted
  uint64_t refused() const { return refused_.load(); }  ///< slvMove refused

 private:
  struct Link;
  struct TcpLink;
  struct UdpLink;
  void serve();
  void handle_session(Link& link);

  BcapControllerConfig config_;
  int listen_fd_ = -1;
  uint16_t port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> moves_{0}, refused_{0};
  std::mutex mutex_;  // guards what follows, shared by the simulator's thread and serve()
  Vec4 measured_ = Vec4::Zero();
  bool have_measured_ = false;
  bool active_ = false;  // a set-point ramp to apply
  Vec4 ramp_from_ = Vec4::Zero(), ramp_to_ = Vec4::Zero();
  int64_t ramp_start_ns_ = 0;
  std::thread thread_;
};

struct NetFtConfig {
  std::string address = "127.0.0.1";
  uint16_t port = 49152;
  double counts_per_force = 1e6;      ///< [counts/N]
  double counts_per_torque = 1e6;     ///< [counts/(N*m)]
  uint16_t calibration_port = 49151;  ///< TCP, READCALINFO
};

/// The `netft:` subsection of the sim section. @throw ConfigError
NetFtConfig netft_config_from_config(const ConfigNode& sim_section);

class NetFt {
 public:
  /// Binds address:port (UDP). @throw std::runtime_error if it cannot.
  explicit NetFt(const NetFtConfig& config);
  ~NetFt();
  NetFt(const NetFt&) = delete;
  NetFt& operator=(const NetFt&) = delete;

  uint16_t port() const { return port_; }
  /// The simulator's thread, every tick: takes the waiting requests and sends `reading` to
  /// the streaming client, if any. Non-blocking, no allocation.
  void publish(const RawReading& reading);
  uint64_t records() const { return records_; }
  uint16_t calibration_port() const { return calibration_port_; }

 private:
  void serve_calibration();

  NetFtConfig config_;
  int fd_ = -1;
  int listen_fd_ = -1, client_fd_ = -1;  // the calibration interface, served from publish()
  uint16_t calibration_port_ = 0;
  uint16_t port_ = 0;
  bool streaming_ = false;
  uint32_t remaining_ = 0;  // 0: forever
  uint32_t rdt_sequence_ = 0, ft_sequence_ = 0;
  uint64_t records_ = 0;
  sockaddr_in client_{};
};

}  // namespace cell::sim
