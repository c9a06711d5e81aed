#include "cell/core/command_line.hpp"

#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cell/core/number_text.hpp"

namespace cell {
int parse_domain_id(const std::string& text, const std::string& what) {
  long long d = 0;
  if (!parse_integer(text, d) || d < 0 || d > 232)
    throw UsageError(what + ": expected a DDS domain id, an integer in [0, 232], got '" + text + "'");
  return static_cast<int>(d);
}

SharedArgs shared_args_from_environment() {
  SharedArgs a;
  if (const char* c = std::getenv("CELL_CONFIG")) a.config_path = c;
  if (const char* p = std::getenv("FASTDDS_DEFAULT_PROFILES_FILE")) a.profiles_path = p;
  if (const char* d = std::getenv("CELL_DOMAIN"); d && *d) {
    a.domain = parse_domain_id(d, "$CELL_DOMAIN");
    a.domain_given = true;
  }
  return a;
}

CommandLine::CommandLine(int argc, char** argv, unsigned shared_flags, SharedArgs defaults)
    : args_(argv, argv + argc), accepted_(shared_flags), shared_(std::move(defaults)) {
  if (args_.empty()) args_.emplace_back("");
}

bool CommandLine::next() {
  if (pos_ + 1 >= args_.size()) {
    pos_ = args_.size() - 1;
    return false;
  }
  ++pos_;
  flag_.clear();
  return true;
}

bool CommandLine::shared() {
  if (is("--help") || is("-h")) throw HelpRequested{};
  if ((accepted_ & kConfigFlag) && is("--config")) {
    shared_.config_path = value();
  } else if ((accepted_ & kDomainFlag) && is("--domain")) {
    shared_.domain = parse_domain_id(value(), "--domain");
    shared_.domain_given = true;
  } else if ((accepted_ & kProfilesFlag) && is("--profiles")) {
    shared_.profiles_path = value();
  } else {
    return false;
  }
  return true;
}

std::string CommandLine::value() {
  const std::string flag = arg();
  if (pos_ + 1 >= args_.size()) throw UsageError(flag + " needs a value");
  ++pos_;
  flag_ = flag;
  return args_[pos_];
}

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  if (!parse_finite_number(text, v)) throw UsageError(what + ": '" + text + "' is not a number");
  return v;
}

double CommandLine::number(double lo, double hi) {
  const std::string v = value();
  double x = 0;
  if (!parse_finite_number(v, x) || x < lo || x > hi)
    fail("expected a number in [" + number_text(lo) + ", " + number_text(hi) + "], got '" + v + "'");
  return x;
}

long long CommandLine::integer(long long lo, long long hi) {
  const std::string v = value();
  long long x = 0;
  if (!parse_integer(v, x) || x < lo || x > hi)
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
  return x;
}

std::vector<std::string> CommandLine::rest() {
  std::vector<std::string> r(args_.begin() + static_cast<std::ptrdiff_t>(pos_ + 1), args_.end());
  pos_ = args_.size() - 1;
  return r;
}

void CommandLine::unknown() const {
  const std::string& a = arg();
  if (a.size() > 1 && a[0] == '-') throw UsageError("unknown flag '" + a + "'");
  throw UsageError("unexpected argument '" + a + "'");
}

void CommandLine::fail(const std::string& message) const {
  throw UsageError((flag_.empty() ? arg() : flag_) + ": " + message);
}

int parse_command_line(const std::string& program, const std::string& usage, const std::function<void()>& parse) {
  try {
    parse();
    return -1;
  } catch (const HelpRequested&) {
    std::cout << usage << (usage.empty() || usage.back() != '\n' ? "\n" : "") << std::flush;
    return 0;
  } catch (const UsageError& e) {
    std::cerr << program << ": " << e.what() << " (see " << program << " --help)" << std::endl;
    return 2;
  }
}

}  // namespace cell
