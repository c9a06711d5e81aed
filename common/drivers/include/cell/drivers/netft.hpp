#pragma once
// ATI Net F/T (and the ATI sensors with its Ethernet interface: NET-FT, Axia80 in RDT mode):
// the Raw Data Transfer (RDT) protocol over UDP (ATI manual 9620-05-NET FT, section
// "UDP interface using RDT"). One request starts the stream; the sensor then sends one
// 36-byte record per sample at the rate set on its own web page (up to 7000 Hz).
//
//   request (8 bytes, big-endian): uint16 header 0x1234, uint16 command, uint32 sample count
//   record (36 bytes, big-endian):  uint32 rdt_sequence, uint32 ft_sequence, uint32 status,
//                                   int32 Fx, Fy, Fz, Tx, Ty, Tz (counts)
//
// Force = counts / counts_per_force, torque = counts / counts_per_torque: both are the
// sensor's calibration values (its web page, or netftapi2.xml: cfgcpf, cfgcpt), with the
// sensor set to report N and N*m. A record with a non-zero status word is a sensor fault:
// it is dropped and reported, so cell-sensor flags the stream stale and the task stops.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/drivers/drivers.hpp"

namespace cell::drivers::netft {

inline constexpr uint16_t kRequestHeader = 0x1234;
inline constexpr std::size_t kRequestSize = 8;
inline constexpr std::size_t kRecordSize = 36;
inline constexpr uint16_t kDefaultPort = 49152;

enum class Command : uint16_t {
  stop_streaming = 0x0000,
  start_realtime_streaming = 0x0002,  ///< one record per sample, as soon as it is measured
};

std::array<uint8_t, kRequestSize> encode_request(Command command, uint32_t sample_count);

struct Record {
  uint32_t rdt_sequence = 0;  ///< counts the records sent since the stream started
  uint32_t ft_sequence = 0;   ///< counts the sensor's internal samples
  uint32_t status = 0;        ///< 0: healthy; any bit set: a fault (see the sensor's manual)
  std::array<int32_t, 6> counts{};
};

/// Decodes one record. False if `size` is not kRecordSize (the caller reports it).
bool decode_record(const uint8_t* data, std::size_t size, Record& out);

struct Config {
  std::string address;          ///< the sensor's IPv4 address or host name
  uint16_t port = kDefaultPort;
  double counts_per_force = 1e6;   ///< [counts/N]
  double counts_per_torque = 1e6;  ///< [counts/(N*m)]
  double rate_hz = 1000;           ///< the RDT rate set on the sensor: checked against what arrives
  double first_record_timeout = 1.0;  ///< [s] the stream must start within this
};

/// The `netft:` subsection of the sensor section (and its rate_hz). @throw ConfigError
Config config_from_config(const ConfigNode& sensor_section);

/// 64-bit record counter from the 32-bit RDT sequence; tells lost and stale records.
class SequenceTracker {
 public:
  enum class Verdict { first, next, after_gap, old };
  /// `old`: a duplicate or a record older than the newest (UDP may reorder): drop it.
  Verdict track(uint32_t rdt_sequence);
  uint64_t sequence() const { return sequence_; }
  uint64_t lost() const { return lost_; }

 private:
  bool started_ = false;
  uint32_t last_ = 0;
  uint64_t sequence_ = 0, lost_ = 0;
};

/// The driver. Constructed = the stream started and its first record received (throws
/// std::runtime_error naming the address otherwise); destroyed = the stream stopped.
class Sensor final : public ForceSensorDriver {
 public:
  explicit Sensor(const Config& config);
  ~Sensor() override;
  Sensor(const Sensor&) = delete;
  Sensor& operator=(const Sensor&) = delete;

  std::string description() const override;
  bool read(RawSample& out, std::chrono::nanoseconds timeout) override;
  bool deliver_to(std::function<void(const RawSample&)> on_reading) override;

  uint64_t delivered() const { return delivered_.load(); }
  uint64_t lost() const { return lost_.load(); }        ///< records missing from the sequence
  uint64_t rejected() const { return rejected_.load(); }  ///< malformed, faulted or out of order

 private:
  // Waits for one datagram, at most `timeout_ns`; true with a good reading in `out`.
  bool receive(RawSample& out, int64_t timeout_ns);
  void check_rate(int64_t now_ns);
  void send(Command command);

  Config config_;
  std::string endpoint_;  ///< "address:port" for messages
  int fd_ = -1;
  SequenceTracker sequence_;
  bool have_pending_ = false;
  RawSample pending_;  ///< the first record, received by the constructor
  std::atomic<uint64_t> delivered_{0}, lost_{0}, rejected_{0};
  int64_t rate_window_start_ns_ = 0;
  uint64_t rate_window_count_ = 0;
  bool rate_checked_ = false;
  LogThrottle size_log_{std::chrono::seconds(1)}, status_log_{std::chrono::seconds(1)},
      gap_log_{std::chrono::seconds(5)}, error_log_{std::chrono::seconds(1)};
  std::function<void(const RawSample&)> on_reading_;
  std::atomic<bool> stopping_{false};
  std::thread receiver_;
};

}  // namespace cell::drivers::netft
