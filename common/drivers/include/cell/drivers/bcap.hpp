#pragma once
// A DENSO SCARA (HSR, HS series on an RC8/RC9 controller) in b-CAP slave mode over TCP, or
// over UDP (`transport: udp`; codec: bcap_codec.hpp; docs/drivers.md for the controller's
// side).
//
// UDP, as DENSO's reference client does it (DENSORobot/orin_bcap,
// CSharp/bCAPClient/Src/bCAPConnectionUDP.cs): one packet per datagram, only the
// controller's datagrams taken (a connected socket); a reply of another serial is a late
// reply to an earlier try and is dropped, not an error; a set-up or shut-down request
// without a reply is sent again, up to `udp_retries` tries in all (1 to 7, the reference's
// RETRY_MIN and RETRY_MAX) within `setup_timeout`, each try with a new serial and the first
// try's serial in the reserved field. A cyclic slvMove is never sent again: no reply within
// cycle + reply_margin fails the driver, as over TCP. An ICMP port unreachable (nothing
// listens on that port) is waited out during set-up like a refused TCP connection.
//
// Set-up, each step a request answered within `setup_timeout` (any failure: the constructor
// undoes what it did, in reverse, and throws naming the step and the controller's error):
//   Controller_Connect(name "", provider, machine = address, option "") -> controller handle
//   Controller_GetRobot(controller, robot, "") -> robot handle
//   the kinematics check: Robot_GetVariable + Variable_GetValue + Variable_Release of the
//     robot variables that hold the arm lengths and the soft limits, compared with the
//     configuration's robot section (lengths equal within 0.5 mm; the configured joint
//     range inside the controller's): a mismatch is an error
//   Robot_Execute(robot, "CurJnt") -> the joints now: the first set-point holds them
//   Robot_Execute "TakeArm" [0, 1], "Motor" [1, 0], "slvChangeMode" 0x002 (J-type, mode 0)
// Then a thread of its own, paced by the controller (mode 0: the controller answers each
// slvMove at its next cycle, `cycle`, 8 ms on an RC8): sends the newest set-point the servo
// wrote with Robot_Execute(robot, "slvMove", VT_R8|VT_ARRAY joints) and publishes the joints
// of the reply as the arm's state, stamped on the reply's arrival, the velocity the
// difference of two replies. The set-point sent is the servo's newest, clamped into the
// joint limits and to what the joint speed limits allow in one cycle from the previous one
// sent: never extrapolated. Joints on the wire are J-type: degrees, J3 in mm
// (J3 = j3_sign * (q3 - j3_offset)).
// Errors in the loop: a failed HRESULT (code, meaning, the controller's message), a reply of
// another serial, a malformed reply, no reply within cycle + reply_margin, the connection
// closed: the driver fails (failed() gives the reason), sends nothing more and delivers no
// state, so the servo faults (FAULT_DRIVER_STALE with that reason) and the task fails.
// After a failed HRESULT the link is still in step: it leaves slave mode, motor off,
// GiveArm, releases and disconnects; after the others it closes the connection, and the
// controller stops the arm for lack of slvMove (its slave-mode watchdog). No reconnection:
// a restart of cell-motion reconnects.
// Destroyed: the loop stopped, then slvChangeMode 0, Motor [0, 0], GiveArm, Robot_Release,
// Controller_Disconnect.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/drivers/bcap_codec.hpp"
#include "cell/drivers/drivers.hpp"
#include "cell/kinematics/scara.hpp"

namespace cell::drivers::bcap {

enum class Transport { tcp, udp };

struct Config {
  std::string address;  ///< the controller's IPv4 address
  uint16_t port = kDefaultPort;
  Transport transport = Transport::tcp;
  int udp_retries = 3;                                   ///< UDP: tries of a set-up or shut-down request in all (1..7)
  std::string provider = "CaoProv.DENSO.RC8";            ///< the ORiN provider of the controller
  std::string robot = "Arm";                             ///< Controller_GetRobot's name
  double cycle = 0.008;                                  ///< [s] the controller's slave-mode cycle
  double reply_margin = 0.004;                           ///< [s] no slvMove reply within cycle + this: an error
  double setup_timeout = 2.0;                            ///< [s] for each set-up and shut-down request
  std::string arm_length_variable = "@ARM_LENGTH";       ///< [mm] (l1, l2)
  std::string lower_limit_variable = "@SOFT_LIMIT_LOW";  ///< J-type units, J1..J4
  std::string upper_limit_variable = "@SOFT_LIMIT_HIGH";
  int j3_sign = 1;               ///< +1: J3 grows with q3 (up); -1: J3 grows downward
  double j3_offset = 0.0;        ///< [m] q3 at J3 = 0
  ScaraGeometry robot_geometry;  ///< the configuration's robot section
};

/// The `bcap:` subsection of the motion section. @throw ConfigError
Config config_from_config(const ConfigNode& motion_section, const ScaraGeometry& robot);

/// cell joints <-> J-type wire values (degrees, J3 in mm).
std::vector<double> to_wire(const Joints& q, const Config& c);
Joints from_wire(const std::vector<double>& j, const Config& c);

/// The servo's newest set-point `target`, as the driver sends it after `previous`: clamped
/// into [q_min, q_max] and each joint within qd_max * cycle of `previous`.
Joints limit_step(const Joints& target, const Joints& previous, const ScaraGeometry& g, double cycle);

class Arm final : public ArmDriver {
 public:
  explicit Arm(const Config& config);  ///< @throw std::runtime_error naming the step that failed
  ~Arm() override;
  Arm(const Arm&) = delete;
  Arm& operator=(const Arm&) = delete;

  std::string description() const override;
  bool read_state(ArmState& out) override;
  bool write_setpoint(const Joints& q, const Joints& qd) override;
  bool failed(std::string& reason) const override;

  uint64_t cycles() const { return cycles_.load(); }    ///< slvMove replies received
  uint64_t clamped() const { return clamped_.load(); }  ///< set-points limited before sending

 private:
  // One request and its reply within `timeout_ns`: false with the reason in error_. Over
  // UDP, `tries` datagrams at most (0: udp_retries), the timeout shared among them.
  bool call(int32_t id, const std::vector<Variant>& args, int64_t timeout_ns, int tries = 0);
  bool call_udp(int tries, int64_t timeout_ns);
  bool accept_reply();  // reply_ in hand: its HRESULT, false with error_ for a failed one
  uint16_t next_serial();
  bool call_or_throw(int32_t id, const std::vector<Variant>& args, const std::string& step);
  bool execute(const std::string& command, const Variant& parameter, int64_t timeout_ns);
  std::vector<double> read_variable(const std::string& name);
  void check_kinematics();
  void loop();
  void fail(const std::string& reason);
  // slave mode off, motor off, GiveArm, release, disconnect: each step once, best effort
  void shut_down();
  void close_socket();

  Config config_;
  std::string endpoint_;
  int fd_ = -1;
  uint16_t serial_ = 0;
  bool refused_ = false;  // UDP: the last call met an ICMP port unreachable
  StreamDecoder stream_;
  std::vector<uint8_t> out_;
  Packet request_, reply_;
  std::string error_;  // of the last call
  int32_t last_hresult_ = 0;
  uint32_t controller_ = 0, robot_ = 0;
  bool have_controller_ = false, have_robot_ = false, arm_taken_ = false, motor_on_ = false, slave_ = false;

  std::thread thread_;
  std::atomic<bool> stopping_{false}, failed_{false};
  std::atomic<uint64_t> cycles_{0}, clamped_{0};
  mutable std::mutex mutex_;  // guards what follows, shared by the servo's thread and loop()
  Joints setpoint_ = Joints::Zero();
  ArmState state_;
  bool new_state_ = false;
  std::string reason_;
  LogThrottle clamp_log_{std::chrono::seconds(5)};
};

}  // namespace cell::drivers::bcap
