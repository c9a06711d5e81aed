// The configuration editor (cell/core/config_edit.hpp): one line changed, the rest of the
// file as written, every edit read back, refusals that name the path and what was found.
#include "cell/core/config_edit.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>
#include <sstream>

#include "cell/core/config.hpp"

using cell::ConfigEdit;
using cell::ConfigError;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError)";
}

const std::string kText =
    "# the cell\n"
    "motion:\n"
    "  rate_hz: 1000        # servo\n"
    "  rate: 5\n"
    "  limits:\n"
    "    z: [0.03, 0.25]    # m\n"
    "    speed: 0.1\n"
    "\n"
    "  # a comment inside the section\n"
    "  command_timeout: 0.02\n"
    "sensor:\n"
    "  rate_hz: 1000\n";

TEST(ConfigEdit, SetsANestedValueAndChangesOnlyItsLine) {
  const std::string out = cell::set_config_value(kText, "motion.limits.speed", "0.25", "cell.yaml");
  std::string expected = kText;
  expected.replace(expected.find("    speed: 0.1"), 14, "    speed: 0.25");
  EXPECT_EQ(out, expected);
  // the same key name elsewhere, and a key that only starts like it, are left alone
  const std::string rate = cell::set_config_value(kText, "sensor.rate_hz", "500", "cell.yaml");
  EXPECT_NE(rate.find("  rate_hz: 1000        # servo\n"), std::string::npos);
  EXPECT_NE(rate.find("  rate: 5\n"), std::string::npos);
  EXPECT_NE(rate.find("sensor:\n  rate_hz: 500\n"), std::string::npos);
  // after a blank line and a comment, still in the section
  EXPECT_NE(cell::set_config_value(kText, "motion.command_timeout", "0.01", "c").find("  command_timeout: 0.01\n"),
            std::string::npos);
}

TEST(ConfigEdit, KeepsTheCommentInItsColumnOrOneSpaceAfterALongerValue) {
  EXPECT_NE(cell::set_config_value(kText, "motion.rate_hz", "250", "c").find("  rate_hz: 250         # servo\n"),
            std::string::npos);
  EXPECT_NE(
      cell::set_config_value(kText, "motion.rate_hz", "1234567890123", "c").find("  rate_hz: 1234567890123 # servo\n"),
      std::string::npos);
}

TEST(ConfigEdit, SetsAFlowSequenceAndReadsItBack) {
  const std::string out = cell::set_config_value(kText, "motion.limits.z", "[0.25, 0.03]", "c");
  EXPECT_NE(out.find("    z: [0.25, 0.03]    # m\n"), std::string::npos);
  const auto z = cell::ConfigNode::parse(out, "c").section("motion").section("limits").numbers<2>("z", 0, 1);
  EXPECT_EQ(z[0], 0.25);
  EXPECT_EQ(z[1], 0.03);
}

TEST(ConfigEdit, KeepsCrLfLineEnds) {
  const std::string crlf = "a:\r\n  b: 1   # one\r\n  c: 2\r\n";
  EXPECT_EQ(cell::set_config_value(crlf, "a.c", "3", "c"), "a:\r\n  b: 1   # one\r\n  c: 3\r\n");
}

TEST(ConfigEdit, RefusesWhatItCannotEditAndSaysWhy) {
  EXPECT_NE(error_of([] {
              cell::set_config_value(kText, "motion.nope", "1", "cell.yaml");
            }).find("cell.yaml: motion.nope: expected the key 'nope' once under 'motion', found 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value(kText, "robot.l1", "1", "c"); }).find("at the top level, found 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value("a:\n  b: 1\n  b: 2\n", "a.b", "3", "c"); }).find("found 2"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value(kText, "motion.limits", "1", "c"); }).find("no value on its line"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value("a: [1, 2\n", "a", "1", "c"); }).find("not valid YAML"),
            std::string::npos);
  // a value that breaks the file is refused when the edit is read back
  EXPECT_NE(error_of([] {
              cell::set_config_value(kText, "sensor.rate_hz", "[1, 2", "c");
            }).find("c (as edited): not valid YAML"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value(kText, "sensor.rate_hz", "1\n2", "c"); }).find("one line"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::set_config_value(kText, "sensor..rate_hz", "1", "c"); }).find("not a key path"),
            std::string::npos);
}

TEST(ConfigEdit, AddsAMissingKeyWithItsSectionsWhenAskedTo) {
  ConfigEdit add;
  add.if_missing = ConfigEdit::IfMissing::add;
  add.added_comment = "  # added";
  const std::string in_section = cell::set_config_value(kText, "sensor.driver", "netft", "c", add);
  EXPECT_NE(in_section.find("sensor:\n  driver: netft  # added\n  rate_hz: 1000\n"), std::string::npos) << in_section;
  const std::string new_sections = cell::set_config_value(kText, "learn.recorder.sync_period", "0.5", "c", add);
  EXPECT_EQ(new_sections, kText + "\nlearn:\n  recorder:\n    sync_period: 0.5  # added\n");
  // only in a variant: an error in a file without base:, added in one with it
  ConfigEdit variant;
  variant.if_missing = ConfigEdit::IfMissing::add_in_variant;
  EXPECT_NE(error_of([&] { cell::set_config_value(kText, "sensor.driver", "netft", "c", variant); }).find("found 0"),
            std::string::npos);
  EXPECT_EQ(cell::set_config_value("base: cell-sim.yaml\n", "sensor.driver", "netft", "c", variant),
            "base: cell-sim.yaml\n\nsensor:\n  driver: netft\n");
  EXPECT_TRUE(cell::config_has_base("base: x.yaml\n", "c"));
  EXPECT_FALSE(cell::config_has_base(kText, "c"));
  // a key that holds a value cannot become a section
  EXPECT_NE(error_of([&] { cell::set_config_value(kText, "sensor.rate_hz.x", "1", "c", add); }).find("holds a value"),
            std::string::npos);
}

TEST(ConfigEdit, RenamesAKeyKeepingItsValueAndComment) {
  const std::string out = cell::rename_config_key(kText, "motion.rate_hz", "rate_hertz", "c");
  EXPECT_NE(out.find("  rate_hertz: 1000        # servo\n"), std::string::npos);
  EXPECT_EQ(out.size(), kText.size() + 3);
  EXPECT_NE(error_of([] { cell::rename_config_key(kText, "motion.rate_hz", "rate", "c"); }).find("already a key"),
            std::string::npos);
  EXPECT_NE(error_of([] { cell::rename_config_key(kText, "motion.rate_hz", "a b", "c"); }).find("not a plain key"),
            std::string::npos);
}

TEST(ConfigEdit, WritesTheFileAtomicallyThroughALink) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cell-config-edit-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  { std::ofstream(dir / "cell.yaml") << kText; }
  fs::permissions(dir / "cell.yaml", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::create_symlink("cell.yaml", dir / "link.yaml");
  cell::set_config_value_in_file((dir / "link.yaml").string(), "sensor.rate_hz", "500");
  EXPECT_TRUE(fs::is_symlink(dir / "link.yaml"));
  std::ifstream in(dir / "cell.yaml");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("sensor:\n  rate_hz: 500\n"), std::string::npos);
  EXPECT_EQ(fs::status(dir / "cell.yaml").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u) << "a temporary file was left behind";
  EXPECT_NE(
      error_of([&] { cell::set_config_value_in_file((dir / "none.yaml").string(), "a", "1"); }).find("cannot open"),
      std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
