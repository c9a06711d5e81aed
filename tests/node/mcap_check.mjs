// node tests/node/mcap_check.mjs FILE.mcap EXPECTED.json [--truncated]
//
// Judges an MCAP file written by cell::mcap with the reference TypeScript reader (@mcap/core)
// against what its writer meant to write (EXPECTED.json, see
// tests/unit/mcap/mcap_fixture_writer.cpp: 64-bit numbers as decimal strings, data as hex).
//
// A complete file is read twice: with McapIndexedReader over a file handle (the summary and
// its CRC, the chunk indexes and message indexes, every chunk's CRC), and with
// McapStreamReader in file order. Checked: every message byte-identical (topic, log_time,
// publish_time, sequence, data) and none missing or extra, the header, every schema (parsed
// by @foxglove/omgidl-parser) and channel, the statistics, the data section CRC, the summary
// offsets, each chunk index against its chunk and message index records.
//
// --truncated: a cut-off file (a killed recorder), read with McapStreamReader only, which
// must yield an exact prefix of the expected messages covering at least every complete chunk
// (EXPECTED.json's messages_in_complete_chunks) and then merely run out of input.
//
// Prints one line and exits 0 if all holds; else prints what differs and exits 1 (2: usage).
import { open, readFile } from "node:fs/promises";

import { parseIDL } from "@foxglove/omgidl-parser";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const OPCODES = {
  1: "Header", 2: "Footer", 3: "Schema", 4: "Channel", 5: "Message", 6: "Chunk", 7: "MessageIndex",
  8: "ChunkIndex", 9: "Attachment", 10: "AttachmentIndex", 11: "Statistics", 12: "Metadata",
  13: "MetadataIndex", 14: "SummaryOffset", 15: "DataEnd",
};

const problems = [];
const problem = (text) => problems.push(text);
const check = (ok, text) => {
  if (!ok) problem(text);
  return ok;
};

function usage() {
  console.error("usage: node tests/node/mcap_check.mjs FILE.mcap EXPECTED.json [--truncated]");
  process.exit(2);
}

function finish(file, summary) {
  if (problems.length > 0) {
    for (const p of problems.slice(0, 30)) console.log(`mcap_check: ${file}: ${p}`);
    if (problems.length > 30) console.log(`mcap_check: ${file}: ... and ${problems.length - 30} more`);
    console.log(`mcap_check: FAILED ${file}: ${problems.length} problem(s)`);
    process.exit(1);
  }
  console.log(`mcap_check: OK ${file}: ${summary}`);
  process.exit(0);
}

// CRC-32 (ISO-HDLC, zlib's), written here so the check does not rest on either side's code.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

const hex = (n) => `0x${n.toString(16).padStart(8, "0")}`;
const u64 = (bytes, at) => new DataView(bytes.buffer, bytes.byteOffset + at, 8).getBigUint64(0, true);
const u16 = (bytes, at) => new DataView(bytes.buffer, bytes.byteOffset + at, 2).getUint16(0, true);
const sameBytes = (a, b) => a.length === b.length && Buffer.compare(Buffer.from(a), Buffer.from(b)) === 0;
const text = new TextDecoder("utf-8", { fatal: true });

// ---- the expectation ---------------------------------------------------------------------

const args = process.argv.slice(2);
const truncated = args.includes("--truncated");
const positional = args.filter((a) => a !== "--truncated");
if (positional.length !== 2 || args.length !== positional.length + (truncated ? 1 : 0)) usage();
const [file, expectedPath] = positional;

let expected;
try {
  expected = JSON.parse(await readFile(expectedPath, "utf8"));
} catch (error) {
  console.log(`mcap_check: FAILED ${file}: cannot read ${expectedPath}: ${error.message}`);
  process.exit(1);
}
const expectedMessages = expected.messages.map((m) => ({
  channelId: m.channel_id,
  topic: m.channel,
  sequence: m.sequence,
  logTime: BigInt(m.log_time),
  publishTime: BigInt(m.publish_time),
  data: Buffer.from(m.data_hex, "hex"),
}));
const expectedSchemas = new Map(expected.schemas.map((s) => [s.id, s]));
const expectedChannels = new Map(expected.channels.map((c) => [c.id, c]));

let bytes;
try {
  bytes = new Uint8Array(await readFile(file));
} catch (error) {
  console.log(`mcap_check: FAILED ${file}: cannot read it: ${error.message}`);
  process.exit(1);
}

function checkSchema(s, where) {
  const e = expectedSchemas.get(s.id);
  if (!check(e !== undefined, `${where}: schema id ${s.id} is not expected`)) return;
  check(s.name === e.name, `${where}: schema ${s.id} name "${s.name}", expected "${e.name}"`);
  check(s.encoding === e.encoding, `${where}: schema ${s.id} encoding "${s.encoding}", expected "${e.encoding}"`);
  let idl;
  try {
    idl = text.decode(s.data);
  } catch {
    problem(`${where}: schema ${s.id} data is not UTF-8`);
    return;
  }
  check(idl === e.data, `${where}: schema ${s.id} data differs from the expected IDL`);
  if (s.encoding === "omgidl") {
    try {
      const names = parseIDL(idl).map((d) => d.name);
      check(names.includes(s.name), `${where}: schema ${s.id} IDL defines ${names.join(", ")}, not "${s.name}"`);
    } catch (error) {
      problem(`${where}: schema ${s.id} IDL does not parse: ${error.message}`);
    }
  }
}

function checkChannel(c, where) {
  const e = expectedChannels.get(c.id);
  if (!check(e !== undefined, `${where}: channel id ${c.id} is not expected`)) return;
  check(c.schemaId === e.schema_id, `${where}: channel ${c.id} schema id ${c.schemaId}, expected ${e.schema_id}`);
  check(c.topic === e.topic, `${where}: channel ${c.id} topic "${c.topic}", expected "${e.topic}"`);
  check(c.messageEncoding === e.message_encoding,
    `${where}: channel ${c.id} message encoding "${c.messageEncoding}", expected "${e.message_encoding}"`);
  const metadata = Object.fromEntries(c.metadata);
  check(JSON.stringify(metadata, Object.keys(metadata).sort()) ===
        JSON.stringify(e.metadata, Object.keys(e.metadata).sort()),
    `${where}: channel ${c.id} metadata ${JSON.stringify(metadata)}, expected ${JSON.stringify(e.metadata)}`);
}

// What differs between a message read and the one expected ("" if nothing).
function messageDifference(got, topicOf, want) {
  const d = [];
  if (got.channelId !== want.channelId) d.push(`channel ${got.channelId} != ${want.channelId}`);
  if (topicOf(got.channelId) !== want.topic) d.push(`topic "${topicOf(got.channelId)}" != "${want.topic}"`);
  if (got.sequence !== want.sequence) d.push(`sequence ${got.sequence} != ${want.sequence}`);
  if (got.logTime !== want.logTime) d.push(`log_time ${got.logTime} != ${want.logTime}`);
  if (got.publishTime !== want.publishTime) d.push(`publish_time ${got.publishTime} != ${want.publishTime}`);
  if (!sameBytes(got.data, want.data)) {
    let i = 0;
    while (i < got.data.length && i < want.data.length && got.data[i] === want.data[i]) i++;
    d.push(`data (${got.data.length} bytes) differs from the expected (${want.data.length} bytes) at byte ${i}`);
  }
  return d.join(", ");
}

// The records McapStreamReader finds in `data`, appended in pieces as a download would be.
function streamRecords(data, { noMagicPrefix = false, piece = 65536 } = {}) {
  const reader = new McapStreamReader({ includeChunks: true, validateCrcs: true, noMagicPrefix });
  const records = [];
  let error;
  try {
    for (let at = 0; at < data.length; at += piece) {
      reader.append(data.subarray(at, Math.min(at + piece, data.length)));
      for (let r; (r = reader.nextRecord()); ) records.push(r);
    }
  } catch (e) {
    error = e;
  }
  return { records, error, done: reader.done(), bytesRemaining: reader.bytesRemaining() };
}

// A stream's data section: its chunks (with their messages), schemas, channels, messages.
function dataSection(records, where) {
  const chunks = [];
  const messages = [];
  const schemasSeen = new Map();
  const channelsSeen = new Map();
  let dataEnd;
  let chunk;  // the chunk whose records the stream is yielding
  for (const r of records) {
    if (dataEnd) break;  // the summary follows
    switch (r.type) {
      case "Chunk":
        chunk = { record: r, messages: [], schemas: 0, channels: 0 };
        chunks.push(chunk);
        break;
      case "Schema":
        checkSchema(r, `${where}: data section schema`);
        if (!schemasSeen.has(r.id)) schemasSeen.set(r.id, r);
        if (chunk) chunk.schemas++;
        break;
      case "Channel":
        checkChannel(r, `${where}: data section channel`);
        check(r.schemaId === 0 || schemasSeen.has(r.schemaId),
          `${where}: channel ${r.id} comes before its schema ${r.schemaId}`);
        if (!channelsSeen.has(r.id)) channelsSeen.set(r.id, r);
        if (chunk) chunk.channels++;
        break;
      case "Message":
        check(chunk !== undefined, `${where}: a message outside any chunk`);
        messages.push(r);
        if (chunk) chunk.messages.push(r);
        break;
      case "DataEnd":
        dataEnd = r;
        chunk = undefined;
        break;
      default:  // MessageIndex and the like end the chunk's records
        chunk = undefined;
    }
  }
  for (const [i, c] of chunks.entries()) {
    check(c.record.compression === "", `${where}: chunk ${i} is compressed ("${c.record.compression}")`);
    check(c.record.uncompressedCrc !== 0, `${where}: chunk ${i} has no CRC`);
    if (c.messages.length > 0) {
      const times = c.messages.map((m) => m.logTime);
      const min = times.reduce((a, b) => (b < a ? b : a));
      const max = times.reduce((a, b) => (b > a ? b : a));
      check(c.record.messageStartTime === min && c.record.messageEndTime === max,
        `${where}: chunk ${i} says log times ${c.record.messageStartTime}..${c.record.messageEndTime}, its messages ${min}..${max}`);
    }
  }
  return { chunks, messages, schemasSeen, channelsSeen, dataEnd };
}

function compareInOrder(got, topicOf, want, where) {
  let differences = 0;
  const n = Math.min(got.length, want.length);
  for (let i = 0; i < n && differences < 10; i++) {
    const d = messageDifference(got[i], topicOf, want[i]);
    if (d) {
      problem(`${where}: message ${i}: ${d}`);
      differences++;
    }
  }
  return differences === 0;
}

// ---- a cut-off file ----------------------------------------------------------------------

if (truncated) {
  const stream = streamRecords(bytes);
  if (stream.error) problem(`McapStreamReader failed (beyond running out of input): ${stream.error.message}`);
  check(!stream.done, "McapStreamReader read a complete file (footer and magic); expected a cut-off one");
  const data = dataSection(stream.records, "stream");
  const topicOf = (id) => data.channelsSeen.get(id)?.topic;
  const complete = expected.messages_in_complete_chunks;
  compareInOrder(data.messages, topicOf, expectedMessages, "stream");
  check(data.messages.length <= expectedMessages.length,
    `${data.messages.length} messages read, more than the ${expectedMessages.length} expected`);
  check(data.messages.length >= complete,
    `${data.messages.length} messages read, fewer than the ${complete} in complete chunks`);
  if (expected.killed_after_chunks !== null) {
    check(data.chunks.length >= expected.killed_after_chunks,
      `${data.chunks.length} chunks read, fewer than the ${expected.killed_after_chunks} written before the kill`);
  }
  check(data.dataEnd === undefined, "a Data End record in a cut-off file");
  let indexed = "";
  try {
    await McapIndexedReader.Initialize({ readable: fileReadable(await open(file, "r")) });
    problem("McapIndexedReader accepted a cut-off file as indexed");
  } catch (error) {
    indexed = `; McapIndexedReader refuses it (${error.message.replace(/ \[library=.*\]$/, "")})`;
  }
  finish(file,
    `cut off at ${bytes.length} bytes: McapStreamReader yielded ${data.messages.length} of ` +
    `${expectedMessages.length} messages from ${data.chunks.length} complete chunks (CRCs valid), ` +
    `an exact prefix of the expected covering the ${complete} in complete chunks; ` +
    `${data.schemasSeen.size} schemas (omgidl parsed) and ${data.channelsSeen.size} channels as expected; ` +
    `then only incomplete input (${stream.bytesRemaining} bytes unparsed)${indexed}`);
}

// ---- a complete file ---------------------------------------------------------------------

function fileReadable(handle) {
  return {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buffer = new Uint8Array(Number(size));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) throw new Error(`short read of ${size} bytes at offset ${offset}`);
      return buffer;
    },
  };
}

const handle = await open(file, "r");
let reader;
try {
  reader = await McapIndexedReader.Initialize({ readable: fileReadable(handle) });
} catch (error) {
  problem(`McapIndexedReader cannot read it: ${error.message}`);
  finish(file, "");
}

// header, schemas, channels
check(reader.header.profile === expected.profile, `profile "${reader.header.profile}", expected "${expected.profile}"`);
check(reader.header.library === expected.library, `library "${reader.header.library}", expected "${expected.library}"`);
check(reader.schemasById.size === expectedSchemas.size,
  `summary has ${reader.schemasById.size} schemas, expected ${expectedSchemas.size}`);
for (const s of reader.schemasById.values()) checkSchema(s, "summary");
check(reader.channelsById.size === expectedChannels.size,
  `summary has ${reader.channelsById.size} channels, expected ${expectedChannels.size}`);
for (const c of reader.channelsById.values()) checkChannel(c, "summary");

// statistics
const expectedCounts = new Map(Object.entries(expected.channel_message_counts).map(([k, v]) => [Number(k), BigInt(v)]));
const logTimes = expectedMessages.map((m) => m.logTime);
const firstTime = logTimes.length ? logTimes.reduce((a, b) => (b < a ? b : a)) : 0n;
const lastTime = logTimes.length ? logTimes.reduce((a, b) => (b > a ? b : a)) : 0n;
const stats = reader.statistics;
if (check(stats !== undefined, "no Statistics record")) {
  check(stats.messageCount === BigInt(expected.message_count),
    `statistics: ${stats.messageCount} messages, expected ${expected.message_count}`);
  check(stats.schemaCount === expectedSchemas.size, `statistics: ${stats.schemaCount} schemas, expected ${expectedSchemas.size}`);
  check(stats.channelCount === expectedChannels.size,
    `statistics: ${stats.channelCount} channels, expected ${expectedChannels.size}`);
  check(stats.chunkCount === reader.chunkIndexes.length,
    `statistics: ${stats.chunkCount} chunks, the summary indexes ${reader.chunkIndexes.length}`);
  check(stats.attachmentCount === 0 && stats.metadataCount === 0, "statistics: attachments or metadata counted");
  check(stats.messageStartTime === firstTime && stats.messageEndTime === lastTime,
    `statistics: log times ${stats.messageStartTime}..${stats.messageEndTime}, expected ${firstTime}..${lastTime}`);
  const counts = [...stats.channelMessageCounts].sort(([a], [b]) => a - b);
  const want = [...expectedCounts].sort(([a], [b]) => a - b);
  check(JSON.stringify(counts, (_, v) => (typeof v === "bigint" ? `${v}` : v)) ===
        JSON.stringify(want, (_, v) => (typeof v === "bigint" ? `${v}` : v)),
    `statistics: channel message counts ${counts.join(" ")}, expected ${want.join(" ")}`);
}

// the CRCs: the summary's was checked by Initialize; the data section's is checked here
check(reader.footer.summaryCrc !== 0, "the footer has no summary CRC");
if (check(reader.dataSectionCrc !== undefined, "the Data End record has no data section CRC")) {
  const computed = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  check(computed === reader.dataSectionCrc,
    `data section CRC ${hex(computed)} computed, Data End says ${hex(reader.dataSectionCrc)}`);
}

// the summary offsets: each group holds only records of its opcode, the groups tile the summary
{
  const groups = [...reader.summaryOffsetsByOpcode.values()].sort((a, b) => Number(a.groupStart - b.groupStart));
  for (const opcode of [3, 4, 8, 11]) {
    check(reader.summaryOffsetsByOpcode.has(opcode), `no summary offset for the ${OPCODES[opcode]} group`);
  }
  let at = reader.footer.summaryStart;
  for (const g of groups) {
    check(g.groupStart === at, `summary offset for ${OPCODES[g.groupOpcode]} starts at ${g.groupStart}, expected ${at}`);
    at = g.groupStart + g.groupLength;
    const slice = bytes.subarray(Number(g.groupStart), Number(g.groupStart + g.groupLength));
    const group = streamRecords(slice, { noMagicPrefix: true });
    if (group.error) problem(`summary group ${OPCODES[g.groupOpcode]}: ${group.error.message}`);
    check(group.bytesRemaining === 0 && group.records.length > 0,
      `summary group ${OPCODES[g.groupOpcode]} at ${g.groupStart} does not hold whole records`);
    check(group.records.every((r) => r.type === OPCODES[g.groupOpcode]),
      `summary group ${OPCODES[g.groupOpcode]} holds ${[...new Set(group.records.map((r) => r.type))].join(", ")}`);
  }
  check(at === reader.footer.summaryOffsetStart,
    `the summary groups end at ${at}, the summary offsets start at ${reader.footer.summaryOffsetStart}`);
}

// each chunk index against its chunk and message index records
for (const [i, ci] of reader.chunkIndexes.entries()) {
  const start = Number(ci.chunkStartOffset);
  const where = `chunk index ${i} (chunk at ${start})`;
  if (!check(bytes[start] === 6, `${where}: no Chunk record there (opcode ${bytes[start]})`)) continue;
  check(9n + u64(bytes, start + 1) === ci.chunkLength, `${where}: chunk_length ${ci.chunkLength} is not the record's`);
  check(u64(bytes, start + 9) === ci.messageStartTime && u64(bytes, start + 17) === ci.messageEndTime,
    `${where}: log times differ from the chunk's`);
  check(ci.compression === "" && ci.compressedSize === ci.uncompressedSize && u64(bytes, start + 25) === ci.uncompressedSize,
    `${where}: compression "${ci.compression}", sizes ${ci.compressedSize}/${ci.uncompressedSize}`);
  let next = ci.chunkStartOffset + ci.chunkLength;
  const offsets = [...ci.messageIndexOffsets].sort(([, a], [, b]) => Number(a - b));
  for (const [channelId, offset] of offsets) {
    check(offset === next, `${where}: message index of channel ${channelId} at ${offset}, expected ${next}`);
    const o = Number(offset);
    check(bytes[o] === 7 && u16(bytes, o + 9) === channelId,
      `${where}: no Message Index record of channel ${channelId} at ${offset}`);
    next = offset + 9n + u64(bytes, o + 1);
  }
  check(next - ci.chunkStartOffset - ci.chunkLength === ci.messageIndexLength,
    `${where}: message_index_length ${ci.messageIndexLength}, the records take ${next - ci.chunkStartOffset - ci.chunkLength}`);
}

// every message, through the indexes (log time order) ...
const byKey = new Map(expectedMessages.map((m) => [`${m.channelId}/${m.sequence}`, m]));
const indexedTopic = (id) => reader.channelsById.get(id)?.topic;
let indexedCount = 0;
try {
  let previous = -1n;
  const seen = new Set();
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    indexedCount++;
    const key = `${m.channelId}/${m.sequence}`;
    const want = byKey.get(key);
    if (!check(want !== undefined, `indexed: unexpected message on channel ${m.channelId}, sequence ${m.sequence}`)) continue;
    check(!seen.has(key), `indexed: message ${key} read twice`);
    seen.add(key);
    const d = messageDifference(m, indexedTopic, want);
    check(!d, `indexed: message ${key}: ${d}`);
    check(m.logTime >= previous, `indexed: log time ${m.logTime} after ${previous}`);
    previous = m.logTime;
  }
  check(seen.size === expectedMessages.length, `indexed: ${seen.size} distinct messages read, expected ${expectedMessages.length}`);
} catch (error) {
  problem(`McapIndexedReader.readMessages failed: ${error.message}`);
}
await handle.close();

// ... and in file order
const stream = streamRecords(bytes);
if (stream.error) problem(`McapStreamReader failed: ${stream.error.message}`);
check(stream.done && stream.bytesRemaining === 0, "McapStreamReader did not end at the footer and the closing magic");
const data = dataSection(stream.records, "stream");
check(data.dataEnd !== undefined, "stream: no Data End record");
check(data.messages.length === expectedMessages.length,
  `stream: ${data.messages.length} messages, expected ${expectedMessages.length}`);
compareInOrder(data.messages, (id) => data.channelsSeen.get(id)?.topic, expectedMessages, "stream");
check(data.chunks.length === reader.chunkIndexes.length,
  `stream: ${data.chunks.length} chunks, the summary indexes ${reader.chunkIndexes.length}`);
check(data.channelsSeen.size === expectedChannels.size, `stream: ${data.channelsSeen.size} channels in the data section`);

const sizes = data.chunks.map((c) => c.messages.length);
finish(file,
  `${expectedMessages.length} messages byte-identical through McapIndexedReader (${indexedCount}, by the indexes) and ` +
  `McapStreamReader (${data.messages.length}, in file order); ${reader.chunkIndexes.length} chunks ` +
  `(${Math.min(...sizes)}..${Math.max(...sizes)} messages each) with chunk and message indexes matching; ` +
  `${reader.schemasById.size} schemas (omgidl parsed), ${reader.channelsById.size} channels, statistics as expected; ` +
  `CRCs valid (data section ${hex(reader.dataSectionCrc)}, summary ${hex(reader.footer.summaryCrc)}, every chunk)`);
