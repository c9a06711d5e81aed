#pragma once
// Replacing a file so that a reader, or a crash, sees either the old contents or the new,
// never a part: written to a temporary file beside it, flushed to disk, renamed over it,
// and the rename made durable (the directory flushed too).

#include <stdexcept>
#include <string>
#include <sys/types.h>

namespace cell {

struct AtomicWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `contents` to `path` atomically, with permission bits `mode`. @throw
/// AtomicWriteError "PATH: what failed: why" (nothing of the old file is changed then)
void write_file_atomically(const std::string& path, const std::string& contents, mode_t mode);

}  // namespace cell
