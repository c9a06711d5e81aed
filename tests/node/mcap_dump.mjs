// A recording of `cellctl record --format mcap` as the reference MCAP reader (@mcap/core)
// reads it: every message, and every schema parsed by @foxglove/omgidl-parser and used to
// decode the channel's first message with @foxglove/omgidl-serialization.
//
//   node mcap_dump.mjs FILE.mcap OUT.tsv [--truncated]
//     writes "topic<TAB>log_time<TAB>publish_time<TAB>hex of the data" per message (in log
//     time order, or file order with --truncated). A complete file is read through its summary and indexes (McapIndexedReader, CRCs
//     checked); --truncated: a file whose recorder was killed, read as a stream
//     (McapStreamReader) up to its last complete chunk. Exit 1 if something does not read,
//     parse or decode, naming it.
import { open, readFile } from "node:fs/promises";
import fs from "node:fs";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const [file, outPath, mode] = process.argv.slice(2);
if (!file || !outPath) {
  console.error("usage: node mcap_dump.mjs FILE.mcap OUT.tsv [--truncated]");
  process.exit(2);
}
const truncated = mode === "--truncated";
const schemas = new Map();
const channels = new Map();
const decoders = new Map();
const out = fs.openSync(outPath, "w");
let messages = 0;

function fail(what) {
  console.error(`mcap_dump: ${file}: ${what}`);
  process.exit(1);
}

function onMessage(m) {
  const ch = channels.get(m.channelId);
  if (!ch) fail(`message on channel ${m.channelId}, which is not defined before it`);
  if (ch.messageEncoding !== "cdr") fail(`${ch.topic}: message encoding ${ch.messageEncoding}, expected cdr`);
  if (!decoders.has(ch.id)) {
    const s = schemas.get(ch.schemaId);
    if (!s) fail(`${ch.topic}: no schema ${ch.schemaId}`);
    if (s.encoding !== "omgidl") fail(`${ch.topic}: schema encoding ${s.encoding}, expected omgidl`);
    let reader;
    try {
      reader = new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data)));
      reader.readMessage(m.data);
    } catch (e) {
      fail(`${ch.topic}: schema ${s.name} does not parse or decode its first message: ${e.message}`);
    }
    decoders.set(ch.id, reader);
  }
  const hex = Buffer.from(m.data.buffer, m.data.byteOffset, m.data.byteLength).toString("hex");
  fs.writeSync(out, `${ch.topic}\t${m.logTime}\t${m.publishTime}\t${hex}\n`);
  messages++;
}

if (truncated) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(await readFile(file));
  for (;;) {
    let r;
    try {
      r = reader.nextRecord();
    } catch (e) {
      fail(`stream reader: ${e.message}`);
    }
    if (!r) break;
    if (r.type === "Schema") schemas.set(r.id, r);
    else if (r.type === "Channel") channels.set(r.id, r);
    else if (r.type === "Message") onMessage(r);
  }
  console.error(`mcap_dump: ${file}: ${messages} messages up to the last complete chunk (cut off: ${!reader.done()})`);
} else {
  const handle = await open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buffer = new Uint8Array(Number(size));
      const { bytesRead } = await handle.read(buffer, 0, buffer.length, Number(offset));
      if (bytesRead !== buffer.length) throw new Error(`short read of ${size} bytes at ${offset}`);
      return buffer;
    },
  };
  let reader;
  try {
    reader = await McapIndexedReader.Initialize({ readable });
  } catch (e) {
    fail(`not a complete, indexed MCAP file: ${e.message}`);
  }
  for (const [id, s] of reader.schemasById) schemas.set(id, s);
  for (const [id, c] of reader.channelsById) channels.set(id, c);
  try {
    for await (const m of reader.readMessages({ validateCrcs: true })) onMessage(m);
  } catch (e) {
    fail(`indexed reader: ${e.message}`);
  }
  const counted = reader.statistics ? Number(reader.statistics.messageCount) : -1;
  if (counted !== messages) fail(`statistics count ${counted} messages, the file has ${messages}`);
  console.error(`mcap_dump: ${file}: ${messages} messages, ${channels.size} channels, ${schemas.size} schemas, ` +
                `${reader.chunkIndexes.length} chunks`);
}
fs.closeSync(out);
