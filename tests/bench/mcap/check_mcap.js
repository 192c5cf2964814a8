// Reads a run's signals.mcap with @mcap/core, MCAP's own reader from the
// npm registry, and compares it with the same run's signals.csv and
// bus.log: message counts per channel, every value, every frame.
//   node check_mcap.js full RUN_DIR...     a finished or interrupted run:
//       the indexed reader (footer, summary CRC, chunk CRCs, the data
//       section's CRC), the run's metadata against summary.json
//   node check_mcap.js partial RUN_DIR...  a SIGKILLed run: the streaming
//       reader recovers every complete chunk; no footer is expected
'use strict';
const fs = require('fs');
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');
const { crc32 } = require('@foxglove/crc');
const { compare: compareRun } = require('./compare.js');

const [mode, ...dirs] = process.argv.slice(2);
const failures = [];
const fail = (dir, what) => failures.push(`${dir}: ${what}`);

function readable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => buf.subarray(Number(offset), Number(offset + length)),
  };
}

async function full(dir) {
  const buf = fs.readFileSync(`${dir}/signals.mcap`);
  const reader = await McapIndexedReader.Initialize({ readable: readable(buf) });  // checks the summary CRC
  if (reader.header.library !== 'hilbench') fail(dir, `header library '${reader.header.library}'`);
  if (reader.dataSectionCrc === undefined) fail(dir, 'no data section CRC');
  else if (crc32(buf.subarray(0, Number(reader.dataEndOffset))) !== reader.dataSectionCrc) fail(dir, 'data section CRC mismatch');
  const byTopic = new Map();
  let prev = -1n;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {  // in log-time order, chunk CRCs checked
    const topic = reader.channelsById.get(msg.channelId).topic;
    if (msg.logTime < prev) fail(dir, `message ${topic} out of log-time order`);
    prev = msg.logTime;
    if (!byTopic.has(topic)) byTopic.set(topic, []);
    byTopic.get(topic).push(JSON.parse(new TextDecoder().decode(msg.data)));
  }
  // readMessages merges channels by time: within a channel, sequence order.
  const stats = reader.statistics;
  for (const [id, ch] of reader.channelsById) {
    const want = Number(stats.channelMessageCounts.get(id) || 0n);
    const got = (byTopic.get(ch.topic) || []).length;
    if (want !== got) fail(dir, `${ch.topic}: statistics say ${want} messages, the reader read ${got}`);
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema || schema.encoding !== 'jsonschema' || ch.messageEncoding !== 'json') fail(dir, `${ch.topic}: schema/encoding`);
  }
  const summary = JSON.parse(fs.readFileSync(`${dir}/summary.json`, 'utf8'));
  let meta;
  for await (const m of reader.readMetadata({ name: 'hilbench.run' })) meta = m.metadata;
  if (!meta) fail(dir, 'no hilbench.run metadata');
  else {
    const complete = summary.verdict !== 'incomplete';
    if (meta.get('verdict') !== summary.verdict) fail(dir, `metadata verdict ${meta.get('verdict')}, summary.json ${summary.verdict}`);
    if (meta.get('complete') !== String(complete)) fail(dir, `metadata complete=${meta.get('complete')}, summary.json ${summary.verdict}`);
    if (meta.get('exit_code') !== String(summary.exit_code)) fail(dir, `metadata exit_code ${meta.get('exit_code')}, summary.json ${summary.exit_code}`);
  }
  const verdicts = byTopic.get('/verdict') || [];
  if (verdicts.length !== 1 || verdicts[0].verdict !== summary.verdict) fail(dir, `/verdict: ${JSON.stringify(verdicts)}`);
  else if (verdicts[0].checks.length !== (summary.checks || []).length) fail(dir, `/verdict has ${verdicts[0].checks.length} checks, summary.json ${(summary.checks || []).length}`);
  const events = (byTopic.get('/events') || []).length;
  const r = compareRun(dir, byTopic, true, fail);
  return `${dir.split('/').pop()}: ${reader.chunkIndexes.length} chunks, ${r.rows} rows, ${r.frames} frames, ${events} events, ${r.values} values equal`;
}

function partial(dir) {
  const buf = fs.readFileSync(`${dir}/signals.mcap`);
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(buf);
  const channels = new Map();
  const byTopic = new Map();
  for (let rec; (rec = reader.nextRecord());) {
    if (rec.type === 'Channel') channels.set(rec.id, rec.topic);
    if (rec.type === 'Message') {
      const topic = channels.get(rec.channelId);
      if (!byTopic.has(topic)) byTopic.set(topic, []);
      byTopic.get(topic).push(JSON.parse(new TextDecoder().decode(rec.data)));
    }
  }
  if (reader.done()) fail(dir, 'a SIGKILLed run\'s file has a footer');
  const r = compareRun(dir, byTopic, false, fail);
  return `${dir.split('/').pop()}: recovered ${r.rows} rows and ${r.frames} frames (of signals.csv's and bus.log's), ${r.values} values equal; ${reader.bytesRemaining()} bytes of an unfinished chunk left`;
}

(async () => {
  if (!['full', 'partial'].includes(mode) || dirs.length === 0) {
    console.error('usage: check_mcap.js full|partial RUN_DIR...');
    process.exit(2);
  }
  for (const dir of dirs) {
    try {
      console.log('mcap ' + (mode === 'full' ? await full(dir) : partial(dir)));
    } catch (e) {
      fail(dir, `@mcap/core: ${e.message}`);
    }
  }
  if (failures.length) {
    console.error(failures.slice(0, 30).join('\n'));
    process.exit(1);
  }
})();
