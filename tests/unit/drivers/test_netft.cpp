// The ATI Net F/T RDT protocol's pure parts: the request and record layouts (big-endian, as
// the ATI manual gives them), the driver's configuration, and the 32-bit sequence's gaps,
// duplicates and wrap-around. The driver over a socket: tests/integration/test_netft_driver.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cell/drivers/netft.hpp"
#include "cell/sensing/wrench_pipeline.hpp"

using namespace cell;
using namespace cell::drivers::netft;

TEST(NetFtRequest, IsTheHeaderTheCommandAndTheSampleCountBigEndian) {
  const auto start = encode_request(Command::start_realtime_streaming, 0);
  const std::array<uint8_t, 8> expected_start{0x12, 0x34, 0x00, 0x02, 0, 0, 0, 0};
  EXPECT_EQ(start, expected_start);
  const auto stop = encode_request(Command::stop_streaming, 0x01020304);
  const std::array<uint8_t, 8> expected_stop{0x12, 0x34, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04};
  EXPECT_EQ(stop, expected_stop);
}

TEST(NetFtRecord, DecodesTheSequencesStatusAndSignedCounts) {
  const uint8_t bytes[36] = {0x00, 0x00, 0x01, 0x00,   // rdt_sequence 256
                             0x00, 0x01, 0x00, 0x00,   // ft_sequence 65536
                             0x80, 0x00, 0x00, 0x01,   // status
                             0x00, 0x0f, 0x42, 0x40,   // Fx 1000000
                             0xff, 0xf0, 0xbd, 0xc0,   // Fy -1000000
                             0x00, 0x00, 0x00, 0x00,   // Fz 0
                             0x7f, 0xff, 0xff, 0xff,   // Tx INT32_MAX
                             0x80, 0x00, 0x00, 0x00,   // Ty INT32_MIN
                             0xff, 0xff, 0xff, 0xff};  // Tz -1
  Record r;
  ASSERT_TRUE(decode_record(bytes, sizeof bytes, r));
  EXPECT_EQ(r.rdt_sequence, 256u);
  EXPECT_EQ(r.ft_sequence, 65536u);
  EXPECT_EQ(r.status, 0x80000001u);
  const std::array<int32_t, 6> counts{1000000, -1000000, 0, 2147483647, -2147483647 - 1, -1};
  EXPECT_EQ(r.counts, counts);
}

TEST(NetFtRecord, AnyOtherSizeIsRefused) {
  uint8_t bytes[64] = {};
  Record r;
  EXPECT_FALSE(decode_record(bytes, 35, r));
  EXPECT_FALSE(decode_record(bytes, 37, r));
  EXPECT_FALSE(decode_record(bytes, 0, r));
  EXPECT_TRUE(decode_record(bytes, 36, r));
}

namespace {
ConfigNode sensor_section(const std::string& netft) {
  return ConfigNode::parse("sensor:\n  rate_hz: 7000\n  netft:\n" + netft, "test.yaml").section("sensor");
}
}  // namespace

TEST(NetFtConfig, ReadsTheSubsectionWithThePortDefaulted) {
  const Config c = config_from_config(
      sensor_section("    address: 192.168.1.1\n    counts_per_force: 1000000\n    counts_per_torque: 1000\n"));
  EXPECT_EQ(c.address, "192.168.1.1");
  EXPECT_EQ(c.port, kDefaultPort);
  EXPECT_EQ(c.counts_per_force, 1e6);
  EXPECT_EQ(c.counts_per_torque, 1e3);
  EXPECT_EQ(c.rate_hz, 7000.0);
}

TEST(NetFtConfig, BadValuesAreRefusedNamingTheKeyAndTheRange) {
  try {
    config_from_config(sensor_section("    address: 10.0.0.2\n    counts_per_force: 0\n    counts_per_torque: 1000\n"));
    FAIL() << "a zero counts_per_force was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.netft.counts_per_force"), std::string::npos) << e.what();
  }
  try {
    config_from_config(
        sensor_section("    address: 10.0.0.2\n    port: 70000\n    counts_per_force: 1\n    counts_per_torque: 1\n"));
    FAIL() << "port 70000 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.netft.port"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("65535"), std::string::npos) << e.what();
  }
  try {
    config_from_config(sensor_section(
        "    address: 10.0.0.2\n    counts_per_force: 1\n    counts_per_torque: 1\n    count_per_torque: 1\n"));
    FAIL() << "a misspelt key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("count_per_torque"), std::string::npos) << e.what();
  }
  EXPECT_THROW(config_from_config(sensor_section("    counts_per_force: 1\n    counts_per_torque: 1\n")),
               ConfigError);  // no address
  try {
    config_from_config(
        sensor_section("    address: ft-sensor.local\n    counts_per_force: 1\n    counts_per_torque: 1\n"));
    FAIL() << "a host name was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.netft.address"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("IPv4"), std::string::npos) << e.what();
  }
}

TEST(NetFtConfig, TheFaultMaskIsAllBitsUnlessSetAndTakesHex) {
  const std::string base = "    address: 10.0.0.2\n    counts_per_force: 1\n    counts_per_torque: 1\n";
  EXPECT_EQ(config_from_config(sensor_section(base)).fault_status_mask, 0xffffffffu);
  EXPECT_EQ(config_from_config(sensor_section(base + "    fault_status_mask: 0xfffeffff\n")).fault_status_mask,
            0xfffeffffu);
  EXPECT_THROW(config_from_config(sensor_section(base + "    fault_status_mask: -1\n")), ConfigError);
}

TEST(NetFtSequence, CountsGapsDropsDuplicatesAndLateRecordsAndCrossesTheWrap) {
  SequenceTracker t;
  using V = SequenceTracker::Verdict;
  EXPECT_EQ(t.track(0xfffffffdu), V::first);
  EXPECT_EQ(t.track(0xfffffffeu), V::next);
  EXPECT_EQ(t.track(0xfffffffeu), V::old);        // a duplicate
  EXPECT_EQ(t.track(0x00000001u), V::after_gap);  // across the wrap, 0xffffffff and 0 lost
  EXPECT_EQ(t.lost(), 2u);
  EXPECT_EQ(t.sequence(), 0xfffffffdull + 4);  // keeps counting past 2^32
  EXPECT_EQ(t.track(0x00000000u), V::old);     // arrived after a newer one
  EXPECT_EQ(t.track(0x00000002u), V::next);
  EXPECT_EQ(t.lost(), 2u);
}

TEST(NetFtSequence, ANewStreamCountsOnFromTheLastRecord) {
  SequenceTracker t;
  using V = SequenceTracker::Verdict;
  t.track(5000);
  EXPECT_EQ(t.track(5001), V::next);
  // the sensor rebooted (or another client restarted it): its sequence starts again
  EXPECT_EQ(t.track(1), V::new_stream);
  EXPECT_EQ(t.sequence(), 5002u);
  EXPECT_EQ(t.track(2), V::next);
  EXPECT_EQ(t.sequence(), 5003u);
  // within the reorder window back: late, not new
  EXPECT_EQ(t.track(3), V::next);
  EXPECT_EQ(t.track(1), V::old);
  // after a start request sent again, the next record starts a new stream whatever its number
  t.restart();
  EXPECT_EQ(t.track(2), V::new_stream);
  EXPECT_EQ(t.sequence(), 5005u);
  EXPECT_EQ(t.lost(), 0u);
}

TEST(NetFtConfig, TheExampleConfigurationIsValid) {
  // the whole sensor section, as cell-sensor reads it: an unknown key would fail finish()
  const ConfigNode root = ConfigNode::load_file(std::string(CELL_CONFIG_DIR) + "/cell-netft.yaml");
  const ConfigNode sensor = root.section("sensor");
  const sensing::PipelineConfig pipeline = sensing::pipeline_config_from_config(sensor);
  EXPECT_EQ(pipeline.force_range, 130.0) << "the transducer's range, not the simulator's";
  sensor.number("stale_timeout", 1e-3, 1.0);
  EXPECT_EQ(sensor.text("driver", {"sim", "netft"}), "netft");
  const Config c = config_from_config(sensor);
  EXPECT_NO_THROW(sensor.finish());
  EXPECT_EQ(c.address, "192.168.1.1");
  EXPECT_EQ(c.port, kDefaultPort);
  EXPECT_EQ(c.rate_hz, 1000.0);
  EXPECT_EQ(c.fault_status_mask, 0xffffffffu);
}

TEST(NetFtCalibration, ReadCalInfoIsTheCommandByteThenReservedZeros) {
  const auto request = encode_calibration_request();
  ASSERT_EQ(request.size(), 20u);
  EXPECT_EQ(request[0], 1);
  for (std::size_t i = 1; i < request.size(); ++i) EXPECT_EQ(request[i], 0) << "byte " << i;
}

TEST(NetFtCalibration, DecodesTheUnitsCountsAndScaleFactorsBigEndian) {
  const uint8_t bytes[24] = {0x12, 0x34,              // header
                             0x01, 0x02,              // lbf, lbf-ft
                             0x00, 0x0f, 0x42, 0x40,  // 1000000 counts per lbf
                             0x00, 0x00, 0x03, 0xe8,  // 1000 counts per lbf-ft
                             0x00, 0x01, 0x00, 0x02, 0x00, 0x03, 0x00, 0x04, 0x00, 0x05, 0x01, 0x00};
  Calibration c;
  ASSERT_TRUE(decode_calibration(bytes, sizeof bytes, c));
  EXPECT_EQ(c.force_unit, 1);
  EXPECT_EQ(c.torque_unit, 2);
  EXPECT_EQ(c.counts_per_force, 1000000u);
  EXPECT_EQ(c.counts_per_torque, 1000u);
  EXPECT_EQ(c.scale_factors[5], 256);
  EXPECT_STREQ(force_unit_name(c.force_unit), "lbf");
  EXPECT_STREQ(torque_unit_name(c.torque_unit), "lbf-ft");
  EXPECT_NEAR(newtons_per_force_unit(1), 4.448222, 1e-6);
  EXPECT_NEAR(newton_metres_per_torque_unit(2), 1.355818, 1e-6);
  EXPECT_EQ(newtons_per_force_unit(9), 0.0) << "an unknown code";
  const auto back = encode_calibration(c);
  EXPECT_TRUE(std::equal(back.begin(), back.end(), bytes));
  uint8_t bad[24];
  std::copy(bytes, bytes + 24, bad);
  bad[0] = 0x13;
  EXPECT_FALSE(decode_calibration(bad, sizeof bad, c)) << "a wrong header";
  EXPECT_FALSE(decode_calibration(bytes, 23, c)) << "short";
}

TEST(NetFtConfig, CountsMayComeFromTheSensorButAreNeededWithoutItsCalibrationPort) {
  const Config c = config_from_config(sensor_section("    address: 192.168.1.1\n"));
  EXPECT_EQ(c.counts_per_force, 0.0) << "read from the sensor at start-up";
  EXPECT_EQ(c.calibration_port, kCalibrationPort);
  try {
    config_from_config(sensor_section("    address: 192.168.1.1\n    calibration_port: 0\n"));
    FAIL() << "no calibration at all was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensor.netft.counts_per_force"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("calibration_port is 0"), std::string::npos) << e.what();
  }
}
