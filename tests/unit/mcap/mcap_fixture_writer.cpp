// mcap_fixture_writer OUT.mcap [--kill-after-chunks N]
//
// Writes a deterministic recording with cell::mcap::Writer for the reference reader
// (tests/node/mcap_check.mjs) to judge: 2 schemas (OMG IDL), 3 channels ("cdr"), 5000
// messages of pseudo-random bytes (fixed seed), 1 to 300 bytes each, log times 1 ms apart with
// up to 2 ms of jitter either way (so they sometimes go backwards), small chunks (4 KiB, or
// 20 ms of log time). Next to it, OUT.mcap.expected.json holds what a reader must find: the
// header, schemas, channels, statistics and every message (64-bit numbers as decimal strings,
// data as hex).
//
// With --kill-after-chunks N the program kills itself (SIGKILL, no close(), no stdio flush)
// right after the N-th chunk reached the file, as a killed recorder would; the JSON then says
// how many messages those N chunks hold.
#include <sys/stat.h>
#include <unistd.h>

#include <cell/mcap/mcap.hpp>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

constexpr const char* kVector3Idl =
    "module cell {\n"
    "  module msg {\n"
    "    struct Vector3 {\n"
    "      double x;\n"
    "      double y;\n"
    "      double z;\n"
    "    };\n"
    "  };\n"
    "};\n";

constexpr const char* kWrenchIdl =
    "module cell {\n"
    "  module msg {\n"
    "    struct Vector3 {\n"
    "      double x;\n"
    "      double y;\n"
    "      double z;\n"
    "    };\n"
    "    struct Wrench {\n"
    "      Vector3 force;\n"
    "      Vector3 torque;\n"
    "    };\n"
    "  };\n"
    "};\n";

constexpr int kMessages = 5000;
constexpr uint64_t kStartNs = 1'700'000'000'000'000'000ULL;

struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string hex(const std::vector<uint8_t>& data) {
  static const char digits[] = "0123456789abcdef";
  std::string out;
  out.reserve(data.size() * 2);
  for (const uint8_t b : data) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

struct Plan {
  cell::mcap::WriterOptions options;
  std::vector<cell::mcap::Schema> schemas;
  std::vector<cell::mcap::Channel> channels;
  std::vector<cell::mcap::Message> messages;
};

Plan make_plan() {
  Plan p;
  p.options.profile = "";
  p.options.library = "cell mcap_fixture_writer";
  p.options.chunk_size = 4096;
  p.options.chunk_max_age_s = 0.020;
  p.schemas = {{1, "cell::msg::Wrench", "omgidl", kWrenchIdl}, {2, "cell::msg::Vector3", "omgidl", kVector3Idl}};
  p.channels = {{0, 1, "/cell/wrench", "cdr", {{"frame_id", "sensor"}, {"rate_hz", "1000"}}},
                {1, 2, "/cell/tcp_velocity", "cdr", {}},
                {2, 2, "/cell/gravity", "cdr", {{"frame_id", "base"}}}};
  SplitMix64 rng{20240601};
  std::map<uint16_t, uint32_t> sequence;
  for (int i = 0; i < kMessages; ++i) {
    cell::mcap::Message m;
    m.channel_id = static_cast<uint16_t>(rng.next() % 3);
    m.sequence = ++sequence[m.channel_id];
    const int64_t jitter = static_cast<int64_t>(rng.next() % 4'000'001) - 2'000'000;  // +-2 ms
    m.log_time = static_cast<uint64_t>(static_cast<int64_t>(kStartNs + static_cast<uint64_t>(i) * 1'000'000) + jitter);
    m.publish_time = m.log_time - rng.next() % 100'000;
    m.data.resize(1 + rng.next() % 300);
    for (uint8_t& b : m.data) b = static_cast<uint8_t>(rng.next());
    p.messages.push_back(std::move(m));
  }
  return p;
}

uint64_t file_size(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    std::perror(path.c_str());
    std::_Exit(1);
  }
  return static_cast<uint64_t>(st.st_size);
}

bool write_expected(const std::string& path, const std::string& mcap, const Plan& p, bool complete,
                    long killed_after_chunks, size_t messages_in_complete_chunks) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::perror(path.c_str());
    return false;
  }
  std::map<uint16_t, uint64_t> counts;
  for (const auto& c : p.channels) counts[c.id] = 0;
  for (const auto& m : p.messages) ++counts[m.channel_id];
  std::fprintf(f, "{\n\"file\": %s,\n\"complete\": %s,\n\"profile\": %s,\n\"library\": %s,\n",
               json_string(mcap).c_str(), complete ? "true" : "false", json_string(p.options.profile).c_str(),
               json_string(p.options.library).c_str());
  std::fprintf(f, "\"schemas\": [\n");
  for (size_t i = 0; i < p.schemas.size(); ++i) {
    const auto& s = p.schemas[i];
    std::fprintf(f, "  {\"id\": %u, \"name\": %s, \"encoding\": %s, \"data\": %s}%s\n", s.id,
                 json_string(s.name).c_str(), json_string(s.encoding).c_str(), json_string(s.data).c_str(),
                 i + 1 < p.schemas.size() ? "," : "");
  }
  std::fprintf(f, "],\n\"channels\": [\n");
  for (size_t i = 0; i < p.channels.size(); ++i) {
    const auto& c = p.channels[i];
    std::string metadata = "{";
    for (const auto& [k, v] : c.metadata) {
      if (metadata.size() > 1) metadata += ", ";
      metadata += json_string(k) + ": " + json_string(v);
    }
    metadata += "}";
    std::fprintf(f, "  {\"id\": %u, \"schema_id\": %u, \"topic\": %s, \"message_encoding\": %s, \"metadata\": %s}%s\n",
                 c.id, c.schema_id, json_string(c.topic).c_str(), json_string(c.message_encoding).c_str(),
                 metadata.c_str(), i + 1 < p.channels.size() ? "," : "");
  }
  std::fprintf(f, "],\n\"message_count\": %zu,\n\"channel_message_counts\": {", p.messages.size());
  bool first = true;
  for (const auto& [id, n] : counts) {
    std::fprintf(f, "%s\"%u\": %llu", first ? "" : ", ", id, static_cast<unsigned long long>(n));
    first = false;
  }
  std::fprintf(f, "},\n");
  if (killed_after_chunks >= 0) {
    std::fprintf(f, "\"killed_after_chunks\": %ld,\n", killed_after_chunks);
  } else {
    std::fprintf(f, "\"killed_after_chunks\": null,\n");
  }
  std::fprintf(f, "\"messages_in_complete_chunks\": %zu,\n\"messages\": [\n", messages_in_complete_chunks);
  std::map<uint16_t, std::string> topics;
  for (const auto& c : p.channels) topics[c.id] = c.topic;
  for (size_t i = 0; i < p.messages.size(); ++i) {
    const auto& m = p.messages[i];
    std::fprintf(f,
                 "  {\"channel_id\": %u, \"channel\": %s, \"log_time\": \"%llu\", \"publish_time\": \"%llu\", "
                 "\"sequence\": %u, \"data_hex\": \"%s\"}%s\n",
                 m.channel_id, json_string(topics[m.channel_id]).c_str(), static_cast<unsigned long long>(m.log_time),
                 static_cast<unsigned long long>(m.publish_time), m.sequence, hex(m.data).c_str(),
                 i + 1 < p.messages.size() ? "," : "");
  }
  std::fprintf(f, "]\n}\n");
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

int usage() {
  std::fprintf(stderr, "usage: mcap_fixture_writer OUT.mcap [--kill-after-chunks N]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 4) return usage();
  const std::string out = argv[1];
  long kill_after = -1;
  if (argc == 4) {
    char* end = nullptr;
    kill_after = std::strtol(argv[3], &end, 10);
    if (std::strcmp(argv[2], "--kill-after-chunks") != 0 || *end != '\0' || kill_after < 1) return usage();
  }
  const std::string expected = out + ".expected.json";
  const Plan plan = make_plan();
  try {
    cell::mcap::Writer writer(out, plan.options);
    for (const auto& s : plan.schemas) {
      if (writer.add_schema(s.name, s.encoding, s.data) != s.id) throw cell::mcap::McapError("unexpected schema id");
    }
    for (const auto& c : plan.channels) {
      if (writer.add_channel(c.schema_id, c.topic, c.message_encoding, c.metadata) != c.id)
        throw cell::mcap::McapError("unexpected channel id");
    }
    // The file grows only when a chunk is written (flushed with its message indexes).
    uint64_t size = file_size(out);
    long chunks = 0;
    for (size_t i = 0; i < plan.messages.size(); ++i) {
      writer.write(plan.messages[i]);
      if (kill_after < 0) continue;
      const uint64_t now = file_size(out);
      if (now == size) continue;
      size = now;
      if (++chunks < kill_after) continue;
      if (!write_expected(expected, out, plan, false, kill_after, i + 1)) return 1;
      std::printf(
          "mcap_fixture_writer: %s: killed after chunk %ld: %zu of %zu messages in complete chunks, %llu bytes\n",
          out.c_str(), chunks, i + 1, plan.messages.size(), static_cast<unsigned long long>(size));
      std::fflush(stdout);
      std::raise(SIGKILL);  // no close(): the open chunk, the summary and the footer are lost
    }
    if (kill_after >= 0) {
      std::fprintf(stderr, "mcap_fixture_writer: only %ld chunks were written before close(), not %ld\n", chunks,
                   kill_after);
      return 1;
    }
    writer.close();
  } catch (const cell::mcap::McapError& e) {
    std::fprintf(stderr, "mcap_fixture_writer: %s\n", e.what());
    return 1;
  }
  if (!write_expected(expected, out, plan, true, -1, plan.messages.size())) return 1;
  std::printf("mcap_fixture_writer: %s: %zu messages on %zu channels, %zu schemas, %llu bytes; expected in %s\n",
              out.c_str(), plan.messages.size(), plan.channels.size(), plan.schemas.size(),
              static_cast<unsigned long long>(file_size(out)), expected.c_str());
  return 0;
}
