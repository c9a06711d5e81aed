#pragma once
// A recording of DDS samples in either of cellctl's formats: the SQLite bag (bag.hpp) or
// MCAP (common/mcap; the format Foxglove, Lichtblick and the MCAP tools read).
//
// In MCAP, each topic is a channel (message encoding "cdr", the payload exactly as DDS
// delivered it, encapsulation header included) with an "omgidl" schema: the IDL text of its
// type. A message's log_time is the reception time, its publish_time the writer's source
// timestamp (CLOCK_REALTIME, ns). What play needs to announce the type as the original
// writer did rides in the channel's metadata: dds.type_name, dds.reliable and
// dds.transient_local ("true"/"false"), dds.type_identifier, dds.type_object,
// dds.type_information (hex of their XTypes 1.1 CDR), dds.dependent_types (one line per type
// the topic's type depends on: "NAME HEX_IDENTIFIER HEX_OBJECT").

#include <memory>
#include <string>
#include <vector>

#include "cell/introspection/bag.hpp"

namespace cell::introspection {

enum class RecordingFormat { sqlite, mcap };

/// `--format` text to a format: "sqlite" or "mcap". @throw BagError naming the allowed ones
RecordingFormat recording_format(const std::string& text);
/// The format a file's name asks for: ".mcap" is MCAP, anything else the SQLite bag.
RecordingFormat format_of_name(const std::string& path);

/// A topic as recorded: the bag's description plus the schema text MCAP carries.
struct RecordedTopic {
  BagTopic topic;                  // id is assigned by the writer
  std::string omg_idl;             // the type's OMG IDL (MCAP schema); may be empty if unresolved
  std::vector<BagType> dependent;  // the types it depends on
};

class RecordingWriter {
 public:
  virtual ~RecordingWriter() = default;
  /// Returns the id to append the topic's samples with.
  virtual int64_t add_topic(const RecordedTopic& t) = 0;
  virtual void append(const BagSample& s) = 0;
  /// Makes what was appended durable as the format allows (a bag commits; an MCAP file
  /// writes its chunks as they fill or age). @throw BagError
  virtual void commit() = 0;
  /// Ends the file (MCAP: its summary and footer). @throw BagError
  virtual void close() = 0;
};

/// Creates `path` (it must not exist). @throw BagError
std::unique_ptr<RecordingWriter> open_recording(const std::string& path, RecordingFormat format, int domain);

/// A whole recording in memory, either format (told apart by the file's first bytes).
struct Recording {
  RecordingFormat format = RecordingFormat::sqlite;
  bool complete = true;  // false: an MCAP file that ends before its summary (a killed recorder)
  std::vector<BagTopic> topics;
  std::vector<BagType> types;
  std::vector<BagSample> samples;  // in file order (the bag: reception order)
};

/// Reads the topics, the types and every sample. @throw BagError (missing file, neither format, a damaged MCAP chunk)
Recording read_recording(const std::string& path);

}  // namespace cell::introspection
