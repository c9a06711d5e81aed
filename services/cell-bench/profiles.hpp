#pragma once
// The DDS profiles cell-bench derives from the cell's (text manipulation of the XML: no
// DDS here).

#include <string>

namespace cell::bench {

/// The whole of the file at `path`; throws std::runtime_error if it cannot be read.
std::string read_text(const std::string& path);

/// From the cell's profiles: every transport descriptor, its use and the initial peers
/// replaced by Fast DDS's shared-memory transport; the QoS (data sharing included) unchanged.
std::string shm_profiles(std::string xml);

}  // namespace cell::bench
