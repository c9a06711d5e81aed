#pragma once
// Edits of a YAML configuration file that change one line and keep everything else as the
// user wrote it (comments, key order, spacing, CRLF line ends): a value set, a key renamed.
// Keys are addressed by a dotted path of block-mapping keys ("sensor.sensor_yaw_deg"). Each
// edit is checked by reading the edited text back with yaml-cpp: the key must hold the new
// value, or the edit is refused. Used by cell-calibrate to write the calibrated angle, and
// by the tests that make variants of the shipped configurations.
//
// Errors are cell::ConfigError naming the file (`origin`), the path and what was found.

#include <string>

namespace cell {

struct ConfigEdit {
  /// What a key the path does not reach makes of the edit: an error, or the key added
  /// (with the sections it needs), always or only in a variant (a file with `base:`, whose
  /// base may set the key: the added key overrides it).
  enum class IfMissing { fail, add, add_in_variant };
  IfMissing if_missing = IfMissing::fail;
  /// Appended to a line this edit adds, e.g. "  # written by cell-calibrate".
  std::string added_comment;
};

/// `text` with the value at `path` replaced by `value` (YAML text: a scalar, or a flow
/// sequence such as "[0.1, 0.2]"); a comment after the old value stays, in its column when
/// the new value fits. @throw ConfigError: not YAML; a key of the path missing (unless
/// `edit.if_missing` adds it) or found more than once at its level; the key holds a block (a
/// section, no value on its line); the edited text does not read back as `value`.
std::string set_config_value(const std::string& text, const std::string& path, const std::string& value,
                             const std::string& origin, const ConfigEdit& edit = {});

/// `text` with the last key of `path` renamed to `new_name` (its value and comment kept).
/// @throw ConfigError as set_config_value, and if `new_name` is already a key at that level.
std::string rename_config_key(const std::string& text, const std::string& path, const std::string& new_name,
                              const std::string& origin);

/// Whether the configuration starts from a base (a top-level `base:` key, cell/core/config.hpp).
/// @throw ConfigError if `text` is not YAML
bool config_has_base(const std::string& text, const std::string& origin);

/// set_config_value on the file at `path_of_file` (through a symbolic link to its target),
/// written back atomically with its permissions kept (cell/core/atomic_file.hpp).
/// @throw ConfigError also when the file cannot be read or written
void set_config_value_in_file(const std::string& path_of_file, const std::string& path, const std::string& value,
                              const ConfigEdit& edit = {});

}  // namespace cell
