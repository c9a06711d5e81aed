#pragma once
// cellctl's introspection commands: topics, echo, rate, latency, record, play.
// They decode samples from the types announced on the wire (common/introspection), not
// from the generated headers. Exit codes: 0 done, 1 nothing received, 2 usage/setup error.

#include <functional>
#include <string>
#include <vector>

namespace cell::cellctl {

struct IntrospectionArgs {
  int domain = 0;
  std::string profiles;
  std::string command;
  std::vector<std::string> rest;
  /// last resort for types whose publisher answers no TypeLookup request
  std::function<void()> builtin_types;
};

bool is_introspection_command(const std::string& command);
int run_introspection(const IntrospectionArgs& a);

}  // namespace cell::cellctl

using cell::cellctl::IntrospectionArgs;
using cell::cellctl::is_introspection_command;
using cell::cellctl::run_introspection;
