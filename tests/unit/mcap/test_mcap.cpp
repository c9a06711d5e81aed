// cell::mcap: what the Writer writes comes back from the Reader byte for byte; the layout is the
// specification's (checked here by walking the records; tests/node/mcap_check.mjs judges the
// files with the reference reader); a cut-off file is read up to its last complete chunk and
// never throws; damage throws McapError naming the file and the offset.
#include <cell/mcap/mcap.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "unit_support.hpp"

namespace {

using cell::mcap::Channel;
using cell::mcap::McapError;
using cell::mcap::Message;
using cell::mcap::Reader;
using cell::mcap::Schema;
using cell::mcap::Writer;
using cell::mcap::WriterOptions;
using cell::test::error_of;
using Bytes = std::vector<uint8_t>;

constexpr uint64_t kSecond = 1'000'000'000;
constexpr const char* kWrenchIdl =
    "module cell { module msg { struct Vector3 { double x; double y; double z; }; "
    "struct Wrench { Vector3 force; Vector3 torque; }; }; };";

// A file of this test's own (tests of two build trees may run at once).
std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "mcap_" + info->test_suite_name() + "_" + info->name() + "_" +
         std::to_string(getpid()) + "_" + name;
}

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void write_file(const std::string& path, const Bytes& bytes, size_t length) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(length));
}

Message message(uint16_t channel, uint32_t sequence, uint64_t log_time, size_t size, uint8_t seed = 0) {
  Message m;
  m.channel_id = channel;
  m.sequence = sequence;
  m.log_time = log_time;
  m.publish_time = log_time - 7;
  m.data.resize(size);
  for (size_t i = 0; i < size; ++i) m.data[i] = static_cast<uint8_t>(seed + 31 * i + sequence);
  return m;
}

std::string describe(const Message& m) {
  return "{channel " + std::to_string(m.channel_id) + ", sequence " + std::to_string(m.sequence) + ", log_time " +
         std::to_string(m.log_time) + ", publish_time " + std::to_string(m.publish_time) + ", " +
         std::to_string(m.data.size()) + " bytes}";
}

bool same(const Message& a, const Message& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence && a.log_time == b.log_time &&
         a.publish_time == b.publish_time && a.data == b.data;
}

::testing::AssertionResult SameMessages(const std::vector<Message>& got, const std::vector<Message>& want) {
  if (got.size() != want.size())
    return ::testing::AssertionFailure() << got.size() << " messages, expected " << want.size();
  for (size_t i = 0; i < got.size(); ++i)
    if (!same(got[i], want[i]))
      return ::testing::AssertionFailure()
             << "message " << i << " is " << describe(got[i]) << ", expected " << describe(want[i]);
  return ::testing::AssertionSuccess();
}

std::vector<Message> read_all(Reader& reader) {
  std::vector<Message> out;
  Message m;
  while (reader.next(m)) out.push_back(m);
  return out;
}

std::vector<Message> read_all(const std::string& path) {
  Reader reader(path);
  return read_all(reader);
}

// ---- the layout, walked independently of the Reader -----------------------------------------

uint64_t le(const Bytes& b, size_t at, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[at + i];
  return v;
}

struct Record {
  uint8_t opcode;
  size_t offset;   // of the opcode
  size_t content;  // offset of the content
  size_t length;   // of the content
  size_t end() const { return content + length; }
};

std::vector<Record> records_in(const Bytes& b, size_t begin, size_t end) {
  std::vector<Record> out;
  size_t at = begin;
  while (at + 9 <= end) {
    const uint64_t length = le(b, at + 1, 8);
    if (length > end - at - 9) break;
    out.push_back({b[at], at, at + 9, static_cast<size_t>(length)});
    at += 9 + static_cast<size_t>(length);
    if (out.back().opcode == 0x02) break;  // the footer
  }
  return out;
}

std::vector<Record> top_level(const Bytes& b) { return records_in(b, 8, b.size()); }

// The records inside an uncompressed chunk.
std::vector<Record> inside(const Bytes& b, const Record& chunk) {
  const size_t records = chunk.content + 8 + 8 + 8 + 4 + 4 + 8;  // compression "" has no bytes
  return records_in(b, records, chunk.end());
}

std::vector<Record> of(const std::vector<Record>& records, uint8_t opcode) {
  std::vector<Record> out;
  for (const Record& r : records)
    if (r.opcode == opcode) out.push_back(r);
  return out;
}

// CRC-32 (zlib's), computed here rather than with the library's own code.
uint32_t crc_of(const Bytes& b, size_t begin, size_t end) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = begin; i < end; ++i) {
    c ^= b[i];
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

// Two channels on two schemas, `n` messages of `size` bytes `step` ns apart.
std::vector<Message> write_file_of(const std::string& path, WriterOptions options, int n, size_t size,
                                   uint64_t step = 1000) {
  Writer w(path, options);
  const uint16_t wrench = w.add_schema("cell::msg::Wrench", "omgidl", kWrenchIdl);
  const uint16_t raw = w.add_schema("raw", "", "");
  const uint16_t a = w.add_channel(wrench, "/cell/wrench", "cdr", {{"frame_id", "sensor"}});
  const uint16_t b = w.add_channel(raw, "/cell/raw", "cdr");
  std::vector<Message> written;
  for (int i = 0; i < n; ++i) {
    written.push_back(message(i % 3 == 2 ? b : a, static_cast<uint32_t>(i + 1), 1000 + step * i, size));
    w.write(written.back());
  }
  w.close();
  return written;
}

// ---- round trip ------------------------------------------------------------------------------

TEST(McapRoundTrip, SchemasChannelsAndMessagesComeBackByteIdentical) {
  const std::string path = temp_path("round_trip.mcap");
  const std::string binary_schema("bin\0ary\xff\x01 schema", 17);
  const std::map<std::string, std::string> metadata{{"frame_id", "sensor"}, {"", ""}, {"k\n", std::string("v\0w", 3)}};
  std::vector<Message> written;
  {
    WriterOptions options;
    options.profile = "cell-test";
    options.chunk_size = 4096;
    Writer w(path, options);
    EXPECT_EQ(w.add_schema("cell::msg::Wrench", "omgidl", kWrenchIdl), 1);
    EXPECT_EQ(w.add_schema("blob", "custom", binary_schema), 2);
    EXPECT_EQ(w.add_channel(1, "/cell/wrench", "cdr", metadata), 0);
    EXPECT_EQ(w.add_channel(2, "/cell/blob", "custom"), 1);
    EXPECT_EQ(w.add_channel(0, "/cell/no_schema", "json"), 2);
    written.push_back(message(0, 1, 5 * kSecond, 48));
    written.push_back(message(1, 0, 0, 0));  // empty data, time 0
    written.push_back(message(2, UINT32_MAX, UINT64_MAX, 3));
    written.push_back(message(0, 2, 6 * kSecond, 100'000));  // far larger than a chunk
    written.back().publish_time = 0;
    written.push_back(message(1, 7, 6 * kSecond + 1, 255, 9));
    for (const Message& m : written) w.write(m);
    EXPECT_EQ(w.messages_written(), written.size());
    w.close();
  }
  Reader r(path);
  EXPECT_TRUE(r.complete());
  ASSERT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.schemas().at(1).name, "cell::msg::Wrench");
  EXPECT_EQ(r.schemas().at(1).encoding, "omgidl");
  EXPECT_EQ(r.schemas().at(1).data, kWrenchIdl);
  EXPECT_EQ(r.schemas().at(2).data, binary_schema);
  ASSERT_EQ(r.channels().size(), 3u);
  const Channel& wrench = r.channels().at(0);
  EXPECT_EQ(wrench.schema_id, 1);
  EXPECT_EQ(wrench.topic, "/cell/wrench");
  EXPECT_EQ(wrench.message_encoding, "cdr");
  EXPECT_EQ(wrench.metadata, metadata);
  EXPECT_EQ(wrench.metadata.at("k\n").size(), 3u);
  EXPECT_EQ(r.channels().at(1).schema_id, 2);
  EXPECT_EQ(r.channels().at(2).schema_id, 0);
  EXPECT_EQ(r.channels().at(2).message_encoding, "json");
  EXPECT_TRUE(SameMessages(read_all(r), written));
  Message m;
  EXPECT_FALSE(r.next(m));  // and stays at the end
}

TEST(McapRoundTrip, SchemasAndChannelsWithoutMessagesAreInTheFileToo) {
  const std::string path = temp_path("unused.mcap");
  {
    Writer w(path);
    const uint16_t used = w.add_schema("used", "omgidl", "module m { struct A { long a; }; };");
    const uint16_t unused = w.add_schema("unused", "omgidl", "module m { struct B { long b; }; };");
    w.add_channel(used, "/used", "cdr");
    w.add_channel(unused, "/unused", "cdr");
    w.write(message(0, 1, 10, 4));
  }
  Reader r(path);
  EXPECT_EQ(r.schemas().size(), 2u);
  EXPECT_EQ(r.channels().size(), 2u);
  // and in the data section, for a reader that does not use the summary
  const Bytes b = read_file(path);
  const auto records = top_level(b);
  size_t data_end = 0;
  for (const Record& rec : records)
    if (rec.opcode == 0x0F) data_end = rec.offset;
  bool unused_channel_in_data = false;
  for (const Record& rec : records)
    if (rec.opcode == 0x04 && rec.offset < data_end) unused_channel_in_data = true;
  EXPECT_TRUE(unused_channel_in_data);
}

// ---- chunks ----------------------------------------------------------------------------------

TEST(McapChunks, ASmallChunkSizeGivesManyChunksEachFollowedByItsMessageIndexes) {
  const std::string path = temp_path("many.mcap");
  WriterOptions options;
  options.chunk_size = 256;
  const auto written = write_file_of(path, options, 1000, 50);
  EXPECT_TRUE(SameMessages(read_all(path), written));

  const Bytes b = read_file(path);
  const auto records = top_level(b);
  const auto chunks = of(records, 0x06);
  EXPECT_GT(chunks.size(), 200u);
  // Header, then (Chunk, Message Index for each of its channels)..., Data End, the summary
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.front().opcode, 0x01);
  size_t i = 1;
  size_t messages = 0;
  while (i < records.size() && records[i].opcode == 0x06) {
    const auto in_chunk = inside(b, records[i]);
    const size_t in_this = of(in_chunk, 0x05).size();
    EXPECT_GT(in_this, 0u);
    messages += in_this;
    // the chunk's records CRC
    const Record& chunk = records[i];
    EXPECT_EQ(le(b, chunk.content + 24, 4), crc_of(b, chunk.content + 40, chunk.end()));
    size_t indexes = 0;
    for (++i; i < records.size() && records[i].opcode == 0x07; ++i) ++indexes;
    EXPECT_GE(indexes, 1u);
    EXPECT_LE(indexes, 2u);
  }
  EXPECT_EQ(messages, written.size());
  ASSERT_LT(i, records.size());
  EXPECT_EQ(records[i].opcode, 0x0F) << "Data End after the last chunk's message indexes";
  const auto statistics = of(records, 0x0B);
  ASSERT_EQ(statistics.size(), 1u);
  EXPECT_EQ(le(b, statistics[0].content, 8), written.size());      // message_count
  EXPECT_EQ(le(b, statistics[0].content + 22, 4), chunks.size());  // chunk_count
  EXPECT_EQ(of(records, 0x08).size(), chunks.size()) << "a Chunk Index per chunk";
}

TEST(McapChunks, AChunkIsClosedOnceAMessageIsChunkMaxAgeAfterItsFirst) {
  const std::string path = temp_path("age.mcap");
  WriterOptions options;
  options.chunk_size = 1 << 30;
  options.chunk_max_age_s = 1.0;
  const std::vector<uint64_t> times = {0, 400, 800, 1200, 1500, 2300, 2600, 2700};  // ms
  {
    Writer w(path, options);
    w.add_channel(0, "/t", "raw");
    for (size_t i = 0; i < times.size(); ++i) w.write(message(0, static_cast<uint32_t>(i), times[i] * 1'000'000, 8));
  }
  const Bytes b = read_file(path);
  const auto chunks = of(top_level(b), 0x06);
  ASSERT_EQ(chunks.size(), 3u);
  // message_start_time, message_end_time and the number of messages of each chunk
  const std::vector<std::tuple<uint64_t, uint64_t, size_t>> want = {
      {0, 1200, 4}, {1500, 2600, 3}, {2700, 2700, 1}};  // the last one closed by close()
  for (size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(le(b, chunks[i].content, 8), std::get<0>(want[i]) * 1'000'000) << "chunk " << i;
    EXPECT_EQ(le(b, chunks[i].content + 8, 8), std::get<1>(want[i]) * 1'000'000) << "chunk " << i;
    EXPECT_EQ(of(inside(b, chunks[i]), 0x05).size(), std::get<2>(want[i])) << "chunk " << i;
  }
}

TEST(McapChunks, LogTimesGoingBackwardsAreKeptAndTheChunkSpansTheirMinimumAndMaximum) {
  const std::string path = temp_path("backwards.mcap");
  WriterOptions options;
  options.chunk_max_age_s = 1.0;
  std::vector<Message> written = {message(0, 1, 5 * kSecond, 4), message(0, 2, 3 * kSecond, 4),
                                  message(0, 3, 5 * kSecond + kSecond / 2, 4), message(0, 4, 1 * kSecond, 4)};
  {
    Writer w(path, options);
    w.add_channel(0, "/t", "raw");
    for (const Message& m : written) w.write(m);
  }
  EXPECT_TRUE(SameMessages(read_all(path), written));
  const Bytes b = read_file(path);
  const auto records = top_level(b);
  const auto chunks = of(records, 0x06);
  ASSERT_EQ(chunks.size(), 1u) << "earlier times do not age a chunk";
  EXPECT_EQ(le(b, chunks[0].content, 8), 1 * kSecond);
  EXPECT_EQ(le(b, chunks[0].content + 8, 8), 5 * kSecond + kSecond / 2);
  // its message index: sorted by log time, each entry the offset of a message of that time
  const auto indexes = of(records, 0x07);
  ASSERT_EQ(indexes.size(), 1u);
  const size_t chunk_records = chunks[0].content + 40;
  ASSERT_EQ(le(b, indexes[0].content + 2, 4), 4u * 16u);
  std::vector<uint64_t> indexed_times;
  for (size_t e = 0; e < 4; ++e) {
    const size_t entry = indexes[0].content + 6 + 16 * e;
    const uint64_t time = le(b, entry, 8);
    const size_t message_at = chunk_records + static_cast<size_t>(le(b, entry + 8, 8));
    EXPECT_EQ(b[message_at], 0x05);
    EXPECT_EQ(le(b, message_at + 9 + 6, 8), time);
    indexed_times.push_back(time);
  }
  EXPECT_EQ(indexed_times, (std::vector<uint64_t>{1 * kSecond, 3 * kSecond, 5 * kSecond, 5 * kSecond + kSecond / 2}));
  const auto statistics = of(records, 0x0B);
  ASSERT_EQ(statistics.size(), 1u);
  EXPECT_EQ(le(b, statistics[0].content + 26, 8), 1 * kSecond);                // message_start_time
  EXPECT_EQ(le(b, statistics[0].content + 34, 8), 5 * kSecond + kSecond / 2);  // message_end_time
}

TEST(McapLayout, EachChunkCarriesTheSchemasAndChannelsNoEarlierChunkCarriedBeforeTheirFirstMessage) {
  const std::string path = temp_path("layout.mcap");
  WriterOptions options;
  options.chunk_size = 1;  // a chunk per message
  {
    Writer w(path, options);
    const uint16_t s1 = w.add_schema("one", "omgidl", "module m { struct One { long a; }; };");
    const uint16_t s2 = w.add_schema("two", "omgidl", "module m { struct Two { long b; }; };");
    w.add_channel(s1, "/a", "cdr");
    w.add_channel(s2, "/b", "cdr");
    w.add_channel(s2, "/c", "cdr");
    w.write(message(0, 1, 1, 4));
    w.write(message(0, 2, 2, 4));
    w.write(message(1, 1, 3, 4));
    w.write(message(2, 1, 4, 4));
  }
  const Bytes b = read_file(path);
  const auto chunks = of(top_level(b), 0x06);
  ASSERT_EQ(chunks.size(), 4u);
  auto opcodes = [&](const Record& chunk) {
    std::vector<int> out;
    for (const Record& r : inside(b, chunk)) out.push_back(r.opcode);
    return out;
  };
  EXPECT_EQ(opcodes(chunks[0]), (std::vector<int>{0x03, 0x04, 0x05}));  // schema one, channel /a, message
  EXPECT_EQ(opcodes(chunks[1]), (std::vector<int>{0x05}));
  EXPECT_EQ(opcodes(chunks[2]), (std::vector<int>{0x03, 0x04, 0x05}));  // schema two, channel /b
  EXPECT_EQ(opcodes(chunks[3]), (std::vector<int>{0x04, 0x05}));        // channel /c: schema two known
}

TEST(McapLayout, TheSummaryIsGroupedByOpcodeAndTheCrcsCoverTheDataAndSummarySections) {
  const std::string path = temp_path("summary.mcap");
  WriterOptions options;
  options.chunk_size = 300;
  write_file_of(path, options, 40, 20);
  const Bytes b = read_file(path);
  ASSERT_GE(b.size(), 8u + 29u + 8u);
  const auto records = top_level(b);
  ASSERT_FALSE(records.empty());
  const Record& footer = records.back();
  ASSERT_EQ(footer.opcode, 0x02);
  EXPECT_EQ(footer.end(), b.size() - 8);
  EXPECT_EQ(Bytes(b.end() - 8, b.end()), Bytes(b.begin(), b.begin() + 8)) << "the closing magic";
  const uint64_t summary_start = le(b, footer.content, 8);
  const uint64_t summary_offset_start = le(b, footer.content + 8, 8);
  size_t data_end = 0;
  std::vector<int> summary, offsets;
  for (const Record& r : records) {
    if (r.opcode == 0x0F) data_end = r.offset;
    if (r.offset >= summary_start && r.offset < summary_offset_start) summary.push_back(r.opcode);
    if (r.offset >= summary_offset_start && r.opcode != 0x02) offsets.push_back(r.opcode);
  }
  ASSERT_GT(data_end, 0u);
  EXPECT_EQ(summary_start, data_end + 9 + 4) << "the summary follows the Data End";
  EXPECT_EQ(le(b, data_end + 9, 4), crc_of(b, 0, data_end)) << "the data section CRC";
  EXPECT_EQ(le(b, footer.content + 16, 4), crc_of(b, summary_start, footer.content + 16)) << "the summary CRC";
  // Schemas, Channels, Chunk Indexes, Statistics, each group together, and a Summary Offset each
  std::vector<int> groups;
  for (const int op : summary)
    if (groups.empty() || groups.back() != op) groups.push_back(op);
  EXPECT_EQ(groups, (std::vector<int>{0x03, 0x04, 0x08, 0x0B}));
  EXPECT_EQ(offsets, (std::vector<int>{0x0E, 0x0E, 0x0E, 0x0E}));
  for (const Record& r : records) {
    if (r.opcode != 0x0E) continue;
    const uint8_t group = b[r.content];
    const uint64_t start = le(b, r.content + 1, 8), length = le(b, r.content + 9, 8);
    const auto in_group = records_in(b, start, start + length);
    ASSERT_FALSE(in_group.empty());
    EXPECT_EQ(in_group.back().end(), start + length);
    for (const Record& g : in_group) EXPECT_EQ(g.opcode, group);
  }
}

// ---- cut-off files ---------------------------------------------------------------------------

TEST(McapTruncation, EveryPrefixOfAFileYieldsTheMessagesOfItsCompleteChunksAndNeverThrows) {
  const std::string path = temp_path("full.mcap");
  const std::string cut = temp_path("cut.mcap");
  WriterOptions options;
  options.chunk_size = 1;  // a chunk per message
  const auto written = write_file_of(path, options, 7, 13);
  const Bytes b = read_file(path);
  std::vector<size_t> chunk_ends;
  for (const Record& r : of(top_level(b), 0x06)) chunk_ends.push_back(r.end());
  ASSERT_EQ(chunk_ends.size(), written.size());

  for (size_t length = 0; length <= b.size(); ++length) {
    SCOPED_TRACE("cut off at " + std::to_string(length) + " of " + std::to_string(b.size()) + " bytes");
    write_file(cut, b, length);
    size_t complete_chunks = 0;
    while (complete_chunks < chunk_ends.size() && chunk_ends[complete_chunks] <= length) ++complete_chunks;
    try {
      Reader r(cut);
      ASSERT_EQ(r.complete(), length == b.size());
      const auto got = read_all(r);
      const std::vector<Message> want(written.begin(), written.begin() + static_cast<long>(complete_chunks));
      ASSERT_TRUE(SameMessages(got, want));
      for (const Message& m : got) {
        ASSERT_EQ(r.channels().count(m.channel_id), 1u) << "the channel of every message read is known";
        ASSERT_EQ(r.schemas().count(r.channels().at(m.channel_id).schema_id), 1u);
      }
    } catch (const McapError& e) {
      FAIL() << "threw: " << e.what();
    }
  }
}

TEST(McapTruncation, ARecorderKilledMidRecordingLeavesEveryClosedChunkReadable) {
  const std::string path = temp_path("killed.mcap");
  WriterOptions options;
  options.chunk_size = 1 << 30;
  options.chunk_max_age_s = 1.0;
  std::vector<Message> planned;
  for (int i = 0; i < 12; ++i) planned.push_back(message(static_cast<uint16_t>(i % 2), i, i * kSecond / 4, 40));
  std::fflush(nullptr);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      Writer w(path, options);
      w.add_schema("cell::msg::Wrench", "omgidl", kWrenchIdl);
      w.add_channel(1, "/a", "cdr");
      w.add_channel(1, "/b", "cdr");
      for (const Message& m : planned) w.write(m);
      std::raise(SIGKILL);  // no close(), no destructor
    } catch (...) {
    }
    _exit(3);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  Reader r(path);
  EXPECT_FALSE(r.complete());
  EXPECT_EQ(r.channels().size(), 2u);
  EXPECT_EQ(r.schemas().size(), 1u);
  // chunks closed at 1.0 s (5 messages) and 2.25 s (5 more); 2.5 s and 2.75 s were in the open one
  EXPECT_TRUE(SameMessages(read_all(r), std::vector<Message>(planned.begin(), planned.begin() + 10)));
}

TEST(McapTruncation, ARecordingStillBeingWrittenCanBeReadUpToItsLastClosedChunk) {
  const std::string path = temp_path("live.mcap");
  WriterOptions options;
  options.chunk_size = 1 << 30;
  options.chunk_max_age_s = 1.0;
  Writer w(path, options);
  w.add_channel(0, "/t", "raw");
  std::vector<Message> written;
  for (int i = 0; i < 7; ++i) {
    written.push_back(message(0, i, i * kSecond / 2, 10));
    w.write(written.back());
  }
  {
    Reader r(path);  // chunks closed at 1.0 s and 2.5 s; 3.0 s still open
    EXPECT_FALSE(r.complete());
    EXPECT_TRUE(SameMessages(read_all(r), std::vector<Message>(written.begin(), written.begin() + 6)));
  }
  w.close();
  Reader r(path);
  EXPECT_TRUE(r.complete());
  EXPECT_TRUE(SameMessages(read_all(r), written));
}

// ---- damage ----------------------------------------------------------------------------------

TEST(McapDamage, AFlippedByteInAChunkIsACrcErrorNamingTheFileAndTheChunksOffset) {
  const std::string path = temp_path("flipped.mcap");
  WriterOptions options;
  options.chunk_size = 200;
  const auto written = write_file_of(path, options, 30, 40);
  Bytes b = read_file(path);
  const auto chunks = of(top_level(b), 0x06);
  ASSERT_GE(chunks.size(), 3u);
  const size_t first_chunk_messages = of(inside(b, chunks[0]), 0x05).size();
  b[chunks[1].end() - 1] ^= 0x10;  // the last data byte of the second chunk's last message
  write_file(path, b, b.size());

  Reader r(path);
  EXPECT_TRUE(r.complete());
  std::vector<Message> got;
  const std::string error = error_of<McapError>([&] {
    Message m;
    while (r.next(m)) got.push_back(m);
  });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "CRC mismatch");
  EXPECT_CONTAINS(error, "chunk at offset " + std::to_string(chunks[1].offset));
  EXPECT_TRUE(SameMessages(got, std::vector<Message>(written.begin(), written.begin() + first_chunk_messages)))
      << "the messages before the damaged chunk";
  Message again;
  EXPECT_EQ(error_of<McapError>([&] { r.next(again); }), error) << "and the same error from then on";

  // cut off as well: still an error, not the end of the file
  const std::string cut = temp_path("flipped_cut.mcap");
  write_file(cut, b, chunks[2].end());
  Reader rc(cut);
  EXPECT_FALSE(rc.complete());
  EXPECT_CONTAINS(error_of<McapError>([&] { read_all(rc); }), "CRC mismatch");
}

TEST(McapDamage, ARecordLengthPastTheDataSectionIsAnErrorInACompleteFileAndTheEndInACutOffOne) {
  const std::string path = temp_path("length.mcap");
  WriterOptions options;
  options.chunk_size = 200;
  const auto written = write_file_of(path, options, 30, 40);
  Bytes b = read_file(path);
  const auto chunks = of(top_level(b), 0x06);
  ASSERT_GE(chunks.size(), 3u);
  const size_t first_chunk_messages = of(inside(b, chunks[0]), 0x05).size();
  const size_t at = chunks[1].offset;
  for (int i = 0; i < 8; ++i) b[at + 1 + i] = static_cast<uint8_t>((uint64_t{1} << 40) >> (8 * i));
  write_file(path, b, b.size());

  Reader r(path);
  ASSERT_TRUE(r.complete());
  const std::string error = error_of<McapError>([&] { read_all(r); });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "offset " + std::to_string(at));
  EXPECT_CONTAINS(error, "runs past the data section");

  const std::string cut = temp_path("length_cut.mcap");
  write_file(cut, b, chunks[2].end());
  Reader rc(cut);
  EXPECT_FALSE(rc.complete());
  std::vector<Message> got;
  EXPECT_NO_THROW(got = read_all(rc));
  EXPECT_TRUE(SameMessages(got, std::vector<Message>(written.begin(), written.begin() + first_chunk_messages)));
}

TEST(McapDamage, AFlippedByteInTheSummaryIsASummaryCrcError) {
  const std::string path = temp_path("summary_flip.mcap");
  write_file_of(path, {}, 10, 10);
  Bytes b = read_file(path);
  const auto records = top_level(b);
  const Record& footer = records.back();
  const uint64_t summary_start = le(b, footer.content, 8);
  b[summary_start + 12] ^= 0x01;  // inside the first summary Schema's name
  write_file(path, b, b.size());
  const std::string error = error_of<McapError>([&] { Reader r(path); });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "summary CRC mismatch");
  EXPECT_CONTAINS(error, "offset " + std::to_string(summary_start));
}

TEST(McapDamage, AFlippedByteOutsideTheChunksIsADataSectionCrcErrorAtItsEnd) {
  const std::string path = temp_path("index_flip.mcap");
  WriterOptions options;
  options.chunk_size = 200;
  const auto written = write_file_of(path, options, 20, 40);
  Bytes b = read_file(path);
  const auto indexes = of(top_level(b), 0x07);
  ASSERT_FALSE(indexes.empty());
  b[indexes[0].end() - 1] ^= 0x01;  // a message offset in the first Message Index
  write_file(path, b, b.size());
  Reader r(path);
  std::vector<Message> got;
  const std::string error = error_of<McapError>([&] {
    Message m;
    while (r.next(m)) got.push_back(m);
  });
  EXPECT_CONTAINS(error, "data section CRC mismatch");
  EXPECT_TRUE(SameMessages(got, written)) << "every message was intact";
}

TEST(McapDamage, AnyDamagedByteIsAnMcapErrorOrGoesUnnoticedButNeverReadsPastTheFile) {
  const std::string path = temp_path("fuzz_source.mcap");
  const std::string damaged = temp_path("fuzz.mcap");
  WriterOptions options;
  options.chunk_size = 120;
  write_file_of(path, options, 12, 17);
  const Bytes original = read_file(path);
  uint64_t state = 12345;
  auto next_random = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  int errors = 0;
  for (int round = 0; round < 1500; ++round) {
    Bytes b = original;
    const size_t at = next_random() % b.size();
    b[at] = static_cast<uint8_t>(next_random());
    const size_t length = round % 2 == 0 ? b.size() : next_random() % (b.size() + 1);  // and cut off, half the time
    write_file(damaged, b, length);
    try {
      Reader r(damaged);
      read_all(r);
    } catch (const McapError&) {
      ++errors;  // anything else fails the test
    }
  }
  EXPECT_GT(errors, 100);
}

// ---- errors ----------------------------------------------------------------------------------

TEST(McapReader, AFileThatIsNotMcapIsAnErrorNamingTheFile) {
  const std::string path = temp_path("not.mcap");
  const std::string text = "# not an MCAP file, a YAML one\nkey: value\n";
  write_file(path, Bytes(text.begin(), text.end()), text.size());
  std::string error = error_of<McapError>([&] { Reader r(path); });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "not an MCAP file");

  const std::string v1 = temp_path("v1.mcap");
  const Bytes magic1 = {0x89, 'M', 'C', 'A', 'P', '1', '\r', '\n', 0x01, 0, 0, 0, 0, 0, 0, 0, 0};
  write_file(v1, magic1, magic1.size());
  error = error_of<McapError>([&] { Reader r(v1); });
  EXPECT_CONTAINS(error, v1);
  EXPECT_CONTAINS(error, "major version '1' is not supported");

  const std::string missing = temp_path("missing.mcap");
  error = error_of<McapError>([&] { Reader r(missing); });
  EXPECT_CONTAINS(error, missing);
  EXPECT_CONTAINS(error, "cannot open");
}

TEST(McapWriter, WritingOnAnUnknownChannelThrowsNamingTheChannel) {
  const std::string path = temp_path("unknown.mcap");
  Writer w(path);
  w.add_channel(0, "/t", "raw");
  w.write(message(0, 1, 1, 3));
  const std::string error = error_of<McapError>([&] { w.write(message(7, 1, 2, 3)); });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "unknown channel id 7");
  EXPECT_EQ(w.messages_written(), 1u);
  w.close();
  EXPECT_EQ(read_all(path).size(), 1u);
}

TEST(McapWriter, AChannelOnAnUnknownSchemaThrowsAndSchemaZeroIsNoSchema) {
  Writer w(temp_path("schema.mcap"));
  EXPECT_CONTAINS(error_of<McapError>([&] { w.add_channel(5, "/t", "cdr"); }), "unknown schema id 5");
  EXPECT_EQ(w.add_schema("s", "omgidl", "module m { struct S { long a; }; };"), 1);
  EXPECT_EQ(w.add_schema("t", "omgidl", "module m { struct T { long a; }; };"), 2);
  EXPECT_EQ(w.add_channel(0, "/none", "json"), 0);
  EXPECT_EQ(w.add_channel(2, "/t", "cdr"), 1);
}

TEST(McapWriter, TheDestructorClosesTheFile) {
  const std::string path = temp_path("destructor.mcap");
  std::vector<Message> written;
  {
    Writer w(path);
    w.add_channel(0, "/t", "raw");
    for (int i = 0; i < 5; ++i) {
      written.push_back(message(0, i, i, 9));
      w.write(written.back());
    }
  }
  Reader r(path);
  EXPECT_TRUE(r.complete());
  EXPECT_EQ(r.channels().size(), 1u);
  EXPECT_TRUE(SameMessages(read_all(r), written));
}

TEST(McapWriter, AnEmptyRecordingIsComplete) {
  const std::string path = temp_path("empty.mcap");
  { Writer w(path); }
  Reader r(path);
  EXPECT_TRUE(r.complete());
  EXPECT_TRUE(r.channels().empty());
  EXPECT_TRUE(read_all(r).empty());
}

TEST(McapWriter, AWriteAfterCloseThrowsAndASecondCloseDoesNothing) {
  const std::string path = temp_path("closed.mcap");
  Writer w(path);
  w.add_channel(0, "/t", "raw");
  w.close();
  EXPECT_NO_THROW(w.close());
  EXPECT_CONTAINS(error_of<McapError>([&] { w.write(message(0, 1, 1, 1)); }), "after close()");
  EXPECT_CONTAINS(error_of<McapError>([&] { w.add_channel(0, "/u", "raw"); }), "after close()");
}

TEST(McapWriter, AFileThatCannotBeCreatedIsAnErrorNamingIt) {
  const std::string path = temp_path("no_such_directory") + "/x.mcap";
  const std::string error = error_of<McapError>([&] { Writer w(path); });
  EXPECT_CONTAINS(error, path);
  EXPECT_CONTAINS(error, "cannot create");
}

TEST(McapWriter, ANegativeChunkMaxAgeIsRejected) {
  WriterOptions options;
  options.chunk_max_age_s = -1.0;
  EXPECT_CONTAINS(error_of<McapError>([&] { Writer w(temp_path("age.mcap"), options); }), "chunk_max_age_s");
}

TEST(McapWriter, AMovedWriterKeepsWritingTheSameFile) {
  const std::string path = temp_path("moved.mcap");
  Writer a(path);
  a.add_channel(0, "/t", "raw");
  a.write(message(0, 1, 1, 4));
  Writer b(std::move(a));
  b.write(message(0, 2, 2, 4));
  b.close();
  EXPECT_EQ(read_all(path).size(), 2u);
}

}  // namespace
