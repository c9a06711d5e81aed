// Unit tests of cell/core/config.hpp: validated YAML access. Every rejection must name the
// file, the dotted field path and what is allowed (STYLE.md, habit 7).

#include "cell/core/config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>

#include "cell/core/periodic.hpp"
#include "unit_support.hpp"

namespace cell {
namespace {

// The message of the ConfigError thrown by `f` ("" and a test failure otherwise).
std::string config_error(const std::function<void()>& f) { return test::error_of<ConfigError>(f); }

// A two-level document, as a service's section of cell.yaml.
constexpr const char* kDoc = R"(
motion:
  rate_hz: 1000
  command_timeout: 0.02
  enabled: true
  driver: sim
  count: 7
  joints: [0.1, -0.2, 0.3, 0.4]
  limits:
    force: 200
)";

ConfigNode motion() { return ConfigNode::parse(kDoc, "cell.yaml").section("motion"); }

TEST(ConfigNode, ReadsGoodValues) {
  ConfigNode m = motion();
  EXPECT_DOUBLE_EQ(m.number("rate_hz", 10, 10000), 1000.0);
  EXPECT_DOUBLE_EQ(m.number("command_timeout", 0.001, 1), 0.02);
  EXPECT_TRUE(m.boolean("enabled"));
  EXPECT_EQ(m.text("driver", {"sim", "real"}), "sim");
  EXPECT_EQ(m.integer("count", 0, 10), 7);
  auto j = m.numbers<4>("joints", -1, 1);
  EXPECT_DOUBLE_EQ(j[0], 0.1);
  EXPECT_DOUBLE_EQ(j[1], -0.2);
  EXPECT_DOUBLE_EQ(j[2], 0.3);
  EXPECT_DOUBLE_EQ(j[3], 0.4);
  EXPECT_DOUBLE_EQ(m.section("limits").number("force", 1, 500), 200.0);
  EXPECT_NO_THROW(m.finish());
}

TEST(ConfigNode, OptionalValuesFallBackWhenAbsentAndAreCheckedWhenPresent) {
  ConfigNode m = motion();
  EXPECT_DOUBLE_EQ(m.number_or("absent", 0.5, 0, 1), 0.5);
  EXPECT_EQ(m.integer_or("absent_i", 3, 0, 10), 3);
  EXPECT_FALSE(m.boolean_or("absent_b", false));
  EXPECT_EQ(m.text_or("absent_t", "x", {"x", "y"}), "x");
  EXPECT_DOUBLE_EQ(m.number_or("rate_hz", 1, 10, 10000), 1000.0);
  std::string msg = config_error([&] { m.number_or("command_timeout", 0.5, 0.1, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.command_timeout");
  EXPECT_CONTAINS(msg, "[0.1, 1]");
}

TEST(ConfigNode, MessageFormatMatchesTheDocumentedExample) {
  ConfigNode m = ConfigNode::parse("motion:\n  command_timeout: 5\n", "cell.yaml").section("motion");
  EXPECT_EQ(config_error([&] { m.number("command_timeout", 0.001, 1); }),
            "cell.yaml: motion.command_timeout: expected a number in [0.001, 1], got '5'");
}

TEST(ConfigNode, MissingKeyNamesFileFieldAndRange) {
  ConfigNode m = motion();
  std::string msg = config_error([&] { m.number("state_timeout", 0.001, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.state_timeout");
  EXPECT_CONTAINS(msg, "missing");
  EXPECT_CONTAINS(msg, "[0.001, 1]");

  msg = config_error([&] { m.section("workspace"); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.workspace");
  EXPECT_CONTAINS(msg, "missing");

  msg = config_error([&] { m.integer("absent", 1, 9); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.absent");
  EXPECT_CONTAINS(msg, "[1, 9]");

  msg = config_error([&] { m.text("absent", {"sim", "netft"}); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.absent");
  EXPECT_CONTAINS(msg, "sim, netft");

  msg = config_error([&] { m.number_list("absent", 3, -1, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.absent");
  EXPECT_CONTAINS(msg, "3 numbers in [-1, 1]");
}

TEST(ConfigNode, OutOfRangeNumberNamesFileFieldRangeAndValue) {
  ConfigNode m = motion();
  std::string msg = config_error([&] { m.number("rate_hz", 10, 500); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.rate_hz");
  EXPECT_CONTAINS(msg, "[10, 500]");
  EXPECT_CONTAINS(msg, "1000");

  msg = config_error([&] { m.integer("count", 0, 5); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.count");
  EXPECT_CONTAINS(msg, "[0, 5]");
  EXPECT_CONTAINS(msg, "7");

  // a number just below the range
  msg = config_error([&] { m.number("command_timeout", 0.021, 1); });
  EXPECT_CONTAINS(msg, "motion.command_timeout");
}

TEST(ConfigNode, WrongTypeNamesFileFieldAndRange) {
  ConfigNode m = motion();
  // a string where a number is expected
  std::string msg = config_error([&] { m.number("driver", 0, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.driver");
  EXPECT_CONTAINS(msg, "[0, 1]");
  // a mapping where a number is expected
  msg = config_error([&] { m.number("limits", 0, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.limits");
  EXPECT_CONTAINS(msg, "[0, 1]");
  // a fractional number where an integer is expected
  msg = config_error([&] { m.integer("command_timeout", 0, 10); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.command_timeout");
  EXPECT_CONTAINS(msg, "[0, 10]");
  // a number where a mapping is expected
  msg = config_error([&] { m.section("rate_hz"); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.rate_hz");
  EXPECT_CONTAINS(msg, "mapping");
  // a string where a boolean is expected
  msg = config_error([&] { m.boolean("driver"); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.driver");
  EXPECT_CONTAINS(msg, "true or false");
}

TEST(ConfigNode, WrongTypeListItemNamesTheItemAndRange) {
  ConfigNode m = ConfigNode::parse("robot:\n  q_min: [0.1, abc, 0.3]\n", "cell.yaml").section("robot");
  std::string msg = config_error([&] { m.number_list("q_min", 3, -7, 7); });
  EXPECT_CONTAINS(msg, "cell.yaml: robot.q_min[1]");
  EXPECT_CONTAINS(msg, "[-7, 7]");
}

TEST(ConfigNode, NonFiniteNumberIsRejectedNamingFileFieldAndRange) {
  for (const char* value : {".nan", ".inf", "-.inf"}) {
    SCOPED_TRACE(value);
    ConfigNode m = ConfigNode::parse(std::string("motion:\n  gain: ") + value + "\n", "cell.yaml").section("motion");
    // the range is deliberately wide enough to accept +-inf if the check were a plain range check
    std::string msg = config_error([&] { m.number("gain", -1e308, 1e308); });
    EXPECT_CONTAINS(msg, "cell.yaml");
    EXPECT_CONTAINS(msg, "motion.gain");
    EXPECT_CONTAINS(msg, "finite");
    EXPECT_CONTAINS(msg, "[-1e+308, 1e+308]");
  }
  ConfigNode m = ConfigNode::parse("robot:\n  q: [0.1, .nan]\n", "cell.yaml").section("robot");
  std::string msg = config_error([&] { m.number_list("q", 2, -1, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml: robot.q[1]");
  EXPECT_CONTAINS(msg, "[-1, 1]");
}

TEST(ConfigNode, WrongListLengthNamesFileFieldAndExpectedSize) {
  ConfigNode m = motion();
  std::string msg = config_error([&] { m.numbers<3>("joints", -1, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.joints");
  EXPECT_CONTAINS(msg, "3 numbers in [-1, 1]");
  // a scalar where a list is expected
  msg = config_error([&] { m.numbers<2>("rate_hz", 0, 1e4); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.rate_hz");
  EXPECT_CONTAINS(msg, "2 numbers in [0, 10000]");
  // an item out of range names the item
  msg = config_error([&] { m.numbers<4>("joints", 0, 1); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.joints[1]");
  EXPECT_CONTAINS(msg, "[0, 1]");
}

TEST(ConfigNode, StringNotAllowedListsTheAllowedValues) {
  ConfigNode m = motion();
  std::string msg = config_error([&] { m.text("driver", {"netft", "ati"}); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.driver");
  EXPECT_CONTAINS(msg, "netft, ati");
  EXPECT_CONTAINS(msg, "sim");
  // a list where a string is expected
  msg = config_error([&] { m.text("joints", {"netft", "ati"}); });
  EXPECT_CONTAINS(msg, "cell.yaml: motion.joints");
}

TEST(ConfigNode, FinishRejectsUnknownKeysNamingThemAndTheKnownOnes) {
  ConfigNode m = ConfigNode::parse("motion:\n  rate_hz: 1000\n  comand_timeout: 0.02\n", "cell.yaml").section("motion");
  m.number("rate_hz", 10, 10000);
  m.number_or("command_timeout", 0.02, 0.001, 1);  // absent (misspelt in the file)
  std::string msg = config_error([&] { m.finish(); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "motion.comand_timeout");
  EXPECT_CONTAINS(msg, "unknown");
  EXPECT_CONTAINS(msg, "command_timeout");
  EXPECT_CONTAINS(msg, "rate_hz");
}

TEST(ConfigNode, FinishAcceptsSectionsThatWereRead) {
  ConfigNode root = ConfigNode::parse(kDoc, "cell.yaml");
  ConfigNode m = root.section("motion");
  for (const auto& k : {"rate_hz", "command_timeout", "count"}) m.number(k, -1e9, 1e9);
  m.boolean("enabled");
  m.text("driver");
  m.number_list("joints", 4, -1, 1);
  ConfigNode l = m.section("limits");
  EXPECT_THROW(l.finish(), ConfigError);  // force not read yet
  l.number("force", 0, 1000);
  EXPECT_NO_THROW(l.finish());
  EXPECT_NO_THROW(m.finish());
  EXPECT_NO_THROW(root.finish());
}

TEST(ConfigNode, MalformedYamlNamesTheOriginAndLine) {
  std::string msg = config_error([] { ConfigNode::parse("motion:\n  rate_hz: [1, 2\n  x: 1\n", "cell.yaml"); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "invalid YAML");

  msg = config_error([] { ConfigNode::parse("- a\n- b\n", "cell.yaml"); });
  EXPECT_CONTAINS(msg, "cell.yaml");
  EXPECT_CONTAINS(msg, "mapping");
}

class ConfigFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = ::testing::TempDir() + "cell_unit_config_" + std::to_string(::getpid()) + "_"; }
  std::string write(const std::string& name, const std::string& text) {
    std::string path = dir_ + name;
    std::ofstream(path) << text;
    written_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const auto& p : written_) std::remove(p.c_str());
  }
  std::string dir_;
  std::vector<std::string> written_;
};

TEST_F(ConfigFile, LoadsAFileAndNamesItInMessages) {
  std::string path = write("good.yaml", "robot:\n  l1: 0.45\n");
  ConfigNode root = ConfigNode::load_file(path);
  EXPECT_EQ(root.file(), path);
  ConfigNode robot = root.section("robot");
  EXPECT_DOUBLE_EQ(robot.number("l1", 0.05, 2), 0.45);
  std::string msg = config_error([&] { robot.number("l2", 0.05, 2); });
  EXPECT_CONTAINS(msg, path + ": robot.l2");
  EXPECT_CONTAINS(msg, "[0.05, 2]");
}

TEST_F(ConfigFile, MalformedFileNamesTheFileAndLine) {
  std::string path = write("bad.yaml", "robot:\n  l1: 0.45\n  q: [1, 2\n");
  std::string msg = config_error([&] { ConfigNode::load_file(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "invalid YAML");
}

TEST_F(ConfigFile, MissingFileNamesTheFile) {
  std::string path = dir_ + "does_not_exist.yaml";
  std::string msg = config_error([&] { ConfigNode::load_file(path); });
  EXPECT_CONTAINS(msg, path);
  EXPECT_CONTAINS(msg, "cannot read");
}

// base: a variant lists what differs from the cell it starts from.
std::string name_of(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

TEST_F(ConfigFile, BaseIsMergedKeyByKeyAndTheVariantWins) {
  const std::string base =
      write("base.yaml",
            "sim:\n  scene: phase1.xml\n  seed: 7\n"
            "motion:\n  command_timeout: 0.05\n  workspace:\n    x: [0.2, 0.8]\n    y: [-0.5, 0.5]\n"
            "learn:\n  min_dt: 0.5\n");
  const std::string variant = write("variant.yaml", "base: " + name_of(base) +
                                                        "\nsim:\n  scene: phase3.xml\n"
                                                        "motion:\n  workspace:\n    x: [0.3, 0.7]\n"
                                                        "task:\n  start: [0.55, 0, 0.08, 0]\n");
  const ConfigNode root = ConfigNode::load_file(variant);
  EXPECT_FALSE(root.has("base")) << "base: is consumed, not a section";
  const ConfigNode sim = root.section("sim");
  EXPECT_EQ(sim.text("scene"), "phase3.xml");  // the variant's
  EXPECT_EQ(sim.integer("seed", 0, 100), 7);   // the base's
  const ConfigNode ws = root.section("motion").section("workspace");
  EXPECT_DOUBLE_EQ(ws.number_list("x", 2, 0, 1)[0], 0.3);  // a list replaces the base's whole
  EXPECT_DOUBLE_EQ(ws.number_list("y", 2, -1, 1)[0], -0.5);
  EXPECT_DOUBLE_EQ(root.section("motion").number("command_timeout", 0, 1), 0.05);
  EXPECT_DOUBLE_EQ(root.section("learn").number("min_dt", 0, 1), 0.5);
  EXPECT_TRUE(root.has("task"));
  // a finished section still rejects a key that neither file should have
  const ConfigNode learn = root.section("learn");
  learn.number("min_dt", 0, 1);
  EXPECT_NO_THROW(learn.finish());
}

TEST_F(ConfigFile, MessagesAndRelativePathsNameTheFileAValueCameFrom) {
  const std::string base = write("base2.yaml", "motion:\n  command_timeout: 5\n  rate_hz: 1000\nsim:\n  seed: 7\n");
  const std::string variant =
      write("variant2.yaml", "base: " + name_of(base) + "\nmotion:\n  rate_hz: 20000\nsim:\n  scene: phase3.xml\n");
  const ConfigNode root = ConfigNode::load_file(variant);
  const ConfigNode motion = root.section("motion");
  EXPECT_CONTAINS(config_error([&] { motion.number("command_timeout", 0.001, 1); }), base + ": motion.command_timeout");
  EXPECT_CONTAINS(config_error([&] { motion.number("rate_hz", 10, 10000); }), variant + ": motion.rate_hz");
  EXPECT_EQ(root.section("sim").file_of("scene"), variant);
  EXPECT_EQ(root.section("sim").file_of("seed"), base);
}

TEST_F(ConfigFile, ABaseOfABaseKeepsItsOrigin) {
  const std::string a = write("a.yaml", "sim:\n  seed: 7\n  scene: a.xml\n");
  const std::string b = write("b.yaml", "base: " + name_of(a) + "\nsim:\n  scene: b.xml\n");
  const std::string c = write("c.yaml", "base: " + name_of(b) + "\nmotion:\n  rate_hz: 1000\n");
  const ConfigNode sim = ConfigNode::load_file(c).section("sim");
  EXPECT_EQ(sim.text("scene"), "b.xml");
  EXPECT_EQ(sim.file_of("scene"), b);
  EXPECT_EQ(sim.file_of("seed"), a);
}

TEST_F(ConfigFile, ABaseChainThatLoopsOrAMissingBaseIsAnError) {
  const std::string x = dir_ + "x.yaml", y = dir_ + "y.yaml";
  write("x.yaml", "base: " + name_of(y) + "\nsim:\n  seed: 1\n");
  write("y.yaml", "base: " + name_of(x) + "\nsim:\n  seed: 2\n");
  const std::string loop = config_error([&] { ConfigNode::load_file(x); });
  EXPECT_CONTAINS(loop, y + ": base: '");  // the file whose base: closes the loop...
  EXPECT_CONTAINS(loop, "makes a loop");
  EXPECT_CONTAINS(loop, "y.yaml -> ");  // ... and the chain
  const std::string lone = write("lone.yaml", "base: nowhere.yaml\nsim:\n  seed: 1\n");
  const std::string missing = config_error([&] { ConfigNode::load_file(lone); });
  EXPECT_CONTAINS(missing, lone + ": base: '");  // the file that names it
  EXPECT_CONTAINS(missing, "nowhere.yaml': cannot read the file");
  const std::string listed = write("listed.yaml", "base: [a, b]\n");
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(listed); }), listed + ": base: expected the path");
}

TEST_F(ConfigFile, AKeyGivenTwiceOrAKeyThatIsNotANameIsAnErrorWithItsLine) {
  const std::string twice = write("twice.yaml", "motion:\n  rate_hz: 1000\n  rate_hz: 500\n");
  const std::string msg = config_error([&] { ConfigNode::load_file(twice); });
  EXPECT_CONTAINS(msg, twice + ":3: motion.rate_hz: given twice (first at line 2)");
  const std::string listkey = write("listkey.yaml", "motion:\n  [1, 2]: 3\n");
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(listkey); }), ":2: motion: a key must be a name");
}

TEST_F(ConfigFile, BinaryHugeAndDeeplyNestedFilesAreRefusedBeforeParsing) {
  const std::string binary = write("binary.yaml", std::string("motion:\n  rate_hz: 1\xff\xfe\n"));
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(binary); }), binary + ": not a text file (byte 20");
  const std::string huge = write("huge.yaml", "# " + std::string(1100000, 'x') + "\n");
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(huge); }), huge + ": larger than 1024 KiB");
  const std::string deep = write("deep.yaml", "a: " + std::string(600, '[') + std::string(600, ']') + "\n");
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(deep); }), "nested deeper than");
  const std::string dir = ::testing::TempDir();
  EXPECT_CONTAINS(config_error([&] { ConfigNode::load_file(dir); }), "is a directory");
}

TEST_F(ConfigFile, ACellConfigurationWithAMisspeltSectionIsRefused) {
  const std::string ok = write("ok.yaml", "sensor:\n  rate_hz: 1000\nlearn:\n  directory: runs\n");
  EXPECT_NO_THROW(load_cell_config(ok));
  const std::string typo = write("typo.yaml", "sensr:\n  rate_hz: 1000\n");
  const std::string msg = config_error([&] { load_cell_config(typo); });
  EXPECT_CONTAINS(msg, typo + ": sensr: unknown section");
  EXPECT_CONTAINS(msg, "allowed at the top level: base, sim, sensor");
}

// periodic.hpp: only what does not depend on the machine's timing.
TEST(PeriodicTimer, CountsCyclesAndKeepsAPositivePeriod) {
  PeriodicTimer t(100000);  // 0.1 ms
  EXPECT_EQ(t.period_ns(), 100000);
  for (int i = 0; i < 3; ++i) t.wait();
  EXPECT_EQ(t.cycles(), 3u);
  EXPECT_GE(t.last_lateness_ns(), 0);
  EXPECT_GT(PeriodicTimer(0).period_ns(), 0);
  EXPECT_GT(PeriodicTimer(-5).period_ns(), 0);
}

TEST(PeriodicTimer, MonotonicClockDoesNotGoBack) {
  int64_t a = monotonic_ns();
  int64_t b = monotonic_ns();
  EXPECT_LE(a, b);
}

}  // namespace
}  // namespace cell
