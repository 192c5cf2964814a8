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

const [mode, ...dirs] = process.argv.slice(2);
const failures = [];
const fail = (dir, what) => failures.push(`${dir}: ${what}`);

function readable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, length) => buf.subarray(Number(offset), Number(offset + length)),
  };
}

// signals.csv as numbers (nan -> null, as the JSON writes it).
function readCsv(path) {
  const lines = fs.readFileSync(path, 'utf8').split('\n').filter((l) => l.length > 0);
  const header = lines[0].split(',');
  const rows = lines.slice(1).map((l) => l.split(',').map((x) => (x === 'nan' || x === '-nan' ? null : Number(x))));
  return { header, rows };
}

// bus.log: "(sec.usec) iface ID#DATA" or "ID##<flags>DATA".
function readBusLog(path) {
  return fs.readFileSync(path, 'utf8').split('\n').filter((l) => l.length > 0).map((l) => {
    const m = /^\((\d+)\.(\d{6})\) (\S+) ([0-9A-F]+)(##[0-9A-F]|#)([0-9A-F]*)$/.exec(l);
    if (!m) return { bad: l };
    return { wall_us: BigInt(m[1]) * 1000000n + BigInt(m[2]), id: parseInt(m[4], 16), idDigits: m[4].length,
             fd: m[5].startsWith('##'), data: m[6] };
  });
}

const same = (a, b) => (a === null && b === null) || a === b;

function compare(dir, byTopic, complete) {
  const csv = readCsv(`${dir}/signals.csv`);
  const bus = readBusLog(`${dir}/bus.log`);
  const col = (name) => {
    const i = csv.header.indexOf(name);
    if (i < 0) fail(dir, `signals.csv has no column ${name}`);
    return i;
  };
  const att = byTopic.get('/attitude') || [];
  const n = complete ? csv.rows.length : att.length;
  if (complete && att.length !== csv.rows.length) fail(dir, `/attitude has ${att.length} messages, signals.csv ${csv.rows.length} rows`);
  if (!complete && (att.length === 0 || att.length > csv.rows.length)) {
    fail(dir, `recovered ${att.length} /attitude messages of signals.csv's ${csv.rows.length} rows`);
  }
  for (const topic of ['/rates', '/motors', '/rotors', '/disturbance', '/controller_status', '/timing']) {
    const got = (byTopic.get(topic) || []).length;
    if (complete ? got !== n : Math.abs(got - att.length) > 1) fail(dir, `${topic} has ${got} messages, /attitude ${att.length}`);
  }
  const checks = {
    '/attitude': ['t_s', 'roll_ref_deg', 'roll_deg', 'pitch_ref_deg', 'pitch_deg', 'yaw_rate_ref_dps', 'yaw_rate_dps', 'yaw_deg'],
    '/rates': ['t_s', 'p_dps', 'q_dps', 'r_dps', 'roll_rate_ref_dps', 'pitch_rate_ref_dps', 'yaw_rate_ref_dps'],
    '/disturbance': ['t_s', 'dist_x_Nm', 'dist_y_Nm', 'dist_z_Nm', 'dhat_x_Nm', 'dhat_y_Nm', 'dhat_z_Nm'],
  };
  let values = 0;
  for (const [topic, fields] of Object.entries(checks)) {
    const msgs = byTopic.get(topic) || [];
    const cols = fields.map(col);
    for (let i = 0; i < Math.min(msgs.length, csv.rows.length); i++) {
      fields.forEach((f, k) => {
        if (!same(msgs[i][f], csv.rows[i][cols[k]])) {
          if (failures.length < 20) fail(dir, `${topic}[${i}].${f} = ${msgs[i][f]}, signals.csv ${csv.rows[i][cols[k]]}`);
        }
        values++;
      });
    }
  }
  const rotors = csv.header.filter((h) => /^motor\d+_esc$/.test(h)).length;
  for (const [topic, key, prefix, suffix] of [['/motors', 'esc', 'motor', '_esc'], ['/rotors', 'speed_radps', 'rotor', '_radps']]) {
    const msgs = byTopic.get(topic) || [];
    const cols = [...Array(rotors).keys()].map((k) => col(`${prefix}${k + 1}${suffix}`));
    for (let i = 0; i < Math.min(msgs.length, csv.rows.length); i++) {
      if (msgs[i][key].length !== rotors) { fail(dir, `${topic}[${i}] has ${msgs[i][key].length} values, ${rotors} rotors`); break; }
      cols.forEach((c, k) => {
        if (!same(msgs[i][key][k], csv.rows[i][c]) && failures.length < 20) {
          fail(dir, `${topic}[${i}][${k}] = ${msgs[i][key][k]}, signals.csv ${csv.rows[i][c]}`);
        }
        values++;
      });
    }
  }
  const can = byTopic.get('/can') || [];
  if (complete && can.length !== bus.length) fail(dir, `/can has ${can.length} messages, bus.log ${bus.length} lines`);
  if (!complete && (can.length === 0 || can.length > bus.length)) fail(dir, `recovered ${can.length} /can messages of bus.log's ${bus.length}`);
  for (let i = 0; i < Math.min(can.length, bus.length); i++) {
    const m = can[i];
    const b = bus[i];
    const id = m.error_frame ? (m.id | 0x20000000) >>> 0 : m.id;
    if (b.bad || BigInt(m.wall_us) !== b.wall_us || id !== b.id || m.fd !== b.fd || m.data !== b.data) {
      fail(dir, `/can[${i}] ${JSON.stringify(m)} against bus.log ${JSON.stringify(b)}`);
      break;
    }
  }
  return { rows: n, values, frames: Math.min(can.length, bus.length) };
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
  const r = compare(dir, byTopic, true);
  return `${dir.split('/').pop()}: ${reader.chunkIndexes.length} chunks, ${r.rows} rows, ${r.frames} frames, ${events} events, ${r.values} values equal`;
}

function partial(dir) {
  const buf = fs.readFileSync(`${dir}/signals.mcap`);
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(buf);
  const channels = new Map();
  const byTopic = new Map();
  let chunks = 0;
  for (let rec; (rec = reader.nextRecord());) {
    if (rec.type === 'Channel') channels.set(rec.id, rec.topic);
    if (rec.type === 'MessageIndex' ) chunks += 0;
    if (rec.type === 'Message') {
      const topic = channels.get(rec.channelId);
      if (!byTopic.has(topic)) byTopic.set(topic, []);
      byTopic.get(topic).push(JSON.parse(new TextDecoder().decode(rec.data)));
    }
  }
  if (reader.done()) fail(dir, 'a SIGKILLed run\'s file has a footer');
  const r = compare(dir, byTopic, false);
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
