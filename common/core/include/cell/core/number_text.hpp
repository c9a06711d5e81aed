#pragma once
// Numbers typed by people: command-line flags, CSV fields, key=value parameters.

#include <string>

namespace cell {

/// Reads the whole of `text` as a finite number: no leading or trailing characters left
/// over, no overflow or underflow, not inf or nan. False (and `out` unspecified) otherwise.
bool parse_finite_number(const std::string& text, double& out);

}  // namespace cell
