#include "cell/introspection/recording.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <sstream>

#include "cell/mcap/mcap.hpp"

namespace cell::introspection {

namespace {

std::string hex(const std::vector<uint8_t>& b) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(b.size() * 2);
  for (uint8_t c : b) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 15]);
  }
  return out;
}

bool unhex(const std::string& h, std::vector<uint8_t>& out) {
  out.clear();
  if (h.size() % 2) return false;
  auto value = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
  };
  for (size_t i = 0; i < h.size(); i += 2) {
    const int hi = value(h[i]), lo = value(h[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(static_cast<uint8_t>(hi * 16 + lo));
  }
  return true;
}

class BagRecording : public RecordingWriter {
 public:
  BagRecording(const std::string& path, int domain) : bag_(path, domain) {}
  int64_t add_topic(const RecordedTopic& t) override {
    const int64_t id = bag_.add_topic(t.topic);
    if (!t.topic.type_idl.empty()) bag_.set_type_idl(id, t.topic.type_idl);
    for (const auto& d : t.dependent) bag_.add_type(d);
    bag_.commit();
    return id;
  }
  void append(const BagSample& s) override { bag_.append(s); }
  void commit() override { bag_.commit(); }
  void close() override { bag_.commit(); }

 private:
  BagWriter bag_;
};

class McapRecording : public RecordingWriter {
 public:
  McapRecording(const std::string& path, int domain) : path_(path) {
    if (access(path.c_str(), F_OK) == 0) throw BagError(path + ": already exists");
    try {
      writer_ = std::make_unique<mcap::Writer>(
          path, mcap::WriterOptions{"", "cell cellctl (domain " + std::to_string(domain) + ")"});
    } catch (const mcap::McapError& e) {
      throw BagError(e.what());
    }
  }
  int64_t add_topic(const RecordedTopic& t) override {
    const BagTopic& b = t.topic;
    std::map<std::string, std::string> meta{{"dds.type_name", b.type_name},
                                            {"dds.reliable", b.reliable ? "true" : "false"},
                                            {"dds.transient_local", b.transient_local ? "true" : "false"}};
    if (!b.type_identifier.empty()) meta["dds.type_identifier"] = hex(b.type_identifier);
    if (!b.type_object.empty()) meta["dds.type_object"] = hex(b.type_object);
    if (!b.type_information.empty()) meta["dds.type_information"] = hex(b.type_information);
    std::string deps;
    for (const auto& d : t.dependent)
      deps += d.type_name + " " + hex(d.type_identifier) + " " + hex(d.type_object) + "\n";
    if (!deps.empty()) meta["dds.dependent_types"] = deps;
    try {
      // a type not resolved has no schema: schema id 0 is MCAP's "no schema"
      const uint16_t schema = t.omg_idl.empty() ? 0 : writer_->add_schema(b.type_name, "omgidl", t.omg_idl);
      return writer_->add_channel(schema, b.name, "cdr", meta);
    } catch (const mcap::McapError& e) {
      throw BagError(e.what());
    }
  }
  void append(const BagSample& s) override {
    mcap::Message m;
    m.channel_id = static_cast<uint16_t>(s.topic_id);
    m.sequence = ++sequence_[m.channel_id];
    m.log_time = static_cast<uint64_t>(s.recv_ns);
    m.publish_time = static_cast<uint64_t>(s.source_ns > 0 ? s.source_ns : s.recv_ns);
    m.data = s.data;
    try {
      writer_->write(m);
    } catch (const mcap::McapError& e) {
      throw BagError(e.what());
    }
  }
  void commit() override {}
  void close() override {
    try {
      writer_->close();
    } catch (const mcap::McapError& e) {
      throw BagError(e.what());
    }
  }

 private:
  std::string path_;
  std::unique_ptr<mcap::Writer> writer_;
  std::map<uint16_t, uint32_t> sequence_;
};

bool starts_with_bytes(const std::string& path, const char* magic, size_t n) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::vector<char> head(n);
  const size_t got = std::fread(head.data(), 1, n, f);
  std::fclose(f);
  return got == n && std::memcmp(head.data(), magic, n) == 0;
}

Recording read_mcap(const std::string& path) {
  Recording r;
  r.format = RecordingFormat::mcap;
  try {
    mcap::Reader reader(path);
    std::map<uint16_t, int64_t> seen;
    mcap::Message m;
    auto topic_of = [&](uint16_t channel_id) {
      // channels are known once their first chunk is read (or from the summary)
      const auto& channels = reader.channels();
      auto c = channels.find(channel_id);
      if (c == channels.end())
        throw BagError(path + ": a message on channel " + std::to_string(channel_id) +
                       ", which no channel record defines");
      BagTopic t;
      t.id = channel_id;
      t.name = c->second.topic;
      auto get = [&](const std::string& k) {
        auto it = c->second.metadata.find(k);
        return it == c->second.metadata.end() ? std::string() : it->second;
      };
      t.type_name = get("dds.type_name");
      const auto& schemas = reader.schemas();
      auto s = schemas.find(c->second.schema_id);
      if (t.type_name.empty() && s != schemas.end()) t.type_name = s->second.name;
      if (s != schemas.end()) t.type_idl = s->second.data;
      t.reliable = get("dds.reliable") == "true";
      t.transient_local = get("dds.transient_local") == "true";
      unhex(get("dds.type_identifier"), t.type_identifier);
      unhex(get("dds.type_object"), t.type_object);
      unhex(get("dds.type_information"), t.type_information);
      std::stringstream deps(get("dds.dependent_types"));
      for (std::string line; std::getline(deps, line);) {
        std::stringstream ls(line);
        std::string name, id, obj;
        BagType bt;
        if (ls >> name >> id >> obj && unhex(id, bt.type_identifier) && unhex(obj, bt.type_object)) {
          bt.type_name = name;
          r.types.push_back(bt);
        }
      }
      r.topics.push_back(t);
      seen[channel_id] = channel_id;
    };
    while (reader.next(m)) {
      if (!seen.count(m.channel_id)) topic_of(m.channel_id);
      r.samples.push_back(
          {m.channel_id, static_cast<int64_t>(m.log_time), static_cast<int64_t>(m.publish_time), std::move(m.data)});
    }
    // channels without messages, known from the summary
    for (const auto& [id, c] : reader.channels())
      if (!seen.count(id)) topic_of(id);
    r.complete = reader.complete();
  } catch (const mcap::McapError& e) {
    throw BagError(e.what());
  }
  return r;
}

}  // namespace

RecordingFormat recording_format(const std::string& text) {
  if (text == "sqlite") return RecordingFormat::sqlite;
  if (text == "mcap") return RecordingFormat::mcap;
  throw BagError("--format: '" + text + "' is not a recording format (allowed: sqlite, mcap)");
}

RecordingFormat format_of_name(const std::string& path) {
  const std::string ext = ".mcap";
  return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0
             ? RecordingFormat::mcap
             : RecordingFormat::sqlite;
}

std::unique_ptr<RecordingWriter> open_recording(const std::string& path, RecordingFormat format, int domain) {
  if (format == RecordingFormat::mcap) return std::make_unique<McapRecording>(path, domain);
  return std::make_unique<BagRecording>(path, domain);
}

Recording read_recording(const std::string& path) {
  if (access(path.c_str(), R_OK) != 0) throw BagError(path + ": cannot read (" + std::strerror(errno) + ")");
  static const char kMcapMagic[] = "\x89MCAP0\r\n";
  if (starts_with_bytes(path, kMcapMagic, 8)) return read_mcap(path);
  Recording r;
  BagReader bag(path);  // says so if it is no bag either
  r.topics = bag.topics();
  r.types = bag.types();
  r.samples = bag.samples({});
  return r;
}

}  // namespace cell::introspection
