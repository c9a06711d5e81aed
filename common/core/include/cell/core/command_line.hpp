#pragma once
// The command line of every program of the cell, read the same way: --help prints the usage
// on stdout and ends with 0; an unknown flag, a missing value or a value out of range ends with
// 2 and a message naming the flag (`cell-eval: --trials: expected an integer in [1, 10000],
// got 'many' (see cell-eval --help)`); the flags several programs share (--config, --domain,
// --profiles) are parsed here once.
//
// Nothing here exits the process: errors are thrown, and parse_command_line() turns them
// into the exit code at the program's boundary.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cell {

/// A bad command line; the message names the flag and what is allowed.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Thrown by CommandLine::shared() on --help / -h.
struct HelpRequested {};

/// The flags several programs share. Which ones a program takes is its choice (SharedFlags).
struct SharedArgs {
  std::string config_path;    ///< --config FILE
  int domain = 0;             ///< --domain N, a DDS domain id in [0, 232]
  bool domain_given = false;  ///< --domain given (or $CELL_DOMAIN set, with from_environment)
  std::string profiles_path;  ///< --profiles FILE, DDS XML profiles
};

/// Bit set of the shared flags a program accepts.
enum SharedFlags : unsigned {
  kNoSharedFlags = 0,
  kConfigFlag = 1u << 0,
  kDomainFlag = 1u << 1,
  kProfilesFlag = 1u << 2,
};

/// The services' defaults: $CELL_CONFIG, $CELL_DOMAIN, $FASTDDS_DEFAULT_PROFILES_FILE.
/// Throws UsageError if $CELL_DOMAIN is not a domain id.
SharedArgs shared_args_from_environment();

/// A DDS domain id in [0, 232] from text; throws UsageError naming `what` otherwise.
int parse_domain_id(const std::string& text, const std::string& what);

/// A finite number from text (a flag's value, or part of one); throws UsageError
/// "WHAT: 'TEXT' is not a number" otherwise.
double parse_number(const std::string& text, const std::string& what);

/// A cursor over argv[1..]: the program's parser asks for the next argument, matches it
/// against its flags, takes values, and leaves anything it does not know to unknown().
class CommandLine {
 public:
  CommandLine(int argc, char** argv, unsigned shared_flags = kNoSharedFlags, SharedArgs defaults = SharedArgs{});

  /// Moves to the next argument; false when there is none left.
  bool next();
  /// The current argument.
  const std::string& arg() const { return args_[pos_]; }
  bool is(const char* flag) const { return arg() == flag; }

  /// --help, and the shared flags this program accepts: parsed into shared_args().
  /// True if the current argument was one of them. Throws HelpRequested on --help / -h.
  bool shared();
  const SharedArgs& shared_args() const { return shared_; }

  /// The argument after the current flag; UsageError "FLAG needs a value" if there is none.
  std::string value();
  /// value() as a finite number in [lo, hi].
  double number(double lo, double hi);
  /// value() as an integer in [lo, hi].
  long long integer(long long lo, long long hi);

  /// The arguments after the current one (a subcommand's), consumed.
  std::vector<std::string> rest();

  /// Throws UsageError for the current argument: "unknown flag '--x'" or "unexpected argument 'x'".
  [[noreturn]] void unknown() const;
  /// Throws UsageError "FLAG: message" for the current flag.
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::vector<std::string> args_;
  std::size_t pos_ = 0;  // args_[0] is the program name
  unsigned accepted_;
  SharedArgs shared_;
  std::string flag_;  // the flag whose value is being read (for messages)
};

/// Runs `parse`, the program's reading of its CommandLine. Returns the code the program must
/// exit with now, or -1 to go on: 0 after --help (`usage` printed on stdout); 2 after a
/// UsageError (printed on stderr as "PROGRAM: message (see PROGRAM --help)").
int parse_command_line(const std::string& program, const std::string& usage, const std::function<void()>& parse);

}  // namespace cell
