// Decodes frames produced by hilbench's C++ encoder with candied, an
// independent DBC implementation from the npm registry, and compares every
// signal with the value the encoder was given (within half an LSB).
//   usage: node crosscheck.js HILBENCH_DBC VECTORS.jsonl
'use strict';
const fs = require('fs');
const { Dbc, Can } = require('candied');

const [dbcPath, vectorsPath] = process.argv.slice(2);
const db = new Dbc().load(fs.readFileSync(dbcPath, 'utf8'));
const can = new Can();
can.database = db;

const byId = new Map();
for (const [, msg] of db.messages) byId.set(msg.id, msg);

let frames = 0;
let signals = 0;
const failures = [];
for (const line of fs.readFileSync(vectorsPath, 'utf8').split('\n')) {
  if (!line.trim()) continue;
  const v = JSON.parse(line);
  const msg = byId.get(v.id);
  if (v.data.length > 8 && (!msg || msg.dlc !== v.data.length)) {
    // candied 2.2.0 reads a DBC message's DLC as one digit and builds only
    // classic frames: it cannot represent a 48-byte CAN FD message. Exit 3
    // says exactly that (run.sh reports it); if a later candied reads the
    // container, the cross-check below runs on it instead.
    console.log(`candied cannot read CAN FD message ${v.id} (${v.data.length} bytes): ` +
                (msg ? `it parsed a DLC of ${msg.dlc}` : 'the message is missing from its parse of the DBC'));
    process.exit(3);
  }
  if (!msg) { failures.push(`id ${v.id}: not in the DBC as candied read it`); continue; }
  // candied's createFrame refuses payloads over 8 bytes (it builds classic
  // frames); its decoder extracts bits from a payload of any length, so a
  // CAN FD container (hilbench_fd.dbc) is handed to it as a frame object.
  const frame = v.data.length > 8 ? { id: v.id, dlc: v.data.length, isExtended: false, payload: v.data }
                                  : can.createFrame(v.id, v.data);
  const bound = can.decode(frame);
  const names = Object.keys(v.values);
  if (bound.boundSignals.size !== names.length) {
    failures.push(`${msg.name}: candied sees ${bound.boundSignals.size} signals, the encoder wrote ${names.length}`);
  }
  for (const name of names) {
    const b = bound.boundSignals.get(name);
    const def = msg.signals.get(name);
    if (!b || !def) { failures.push(`${msg.name}.${name}: missing in candied's decode`); continue; }
    const halfLsb = 0.5 * def.factor * (1 + 1e-9) + 1e-12;
    const err = Math.abs(b.value - v.values[name]);
    if (!(err <= halfLsb)) {
      failures.push(`${msg.name}.${name}: candied ${b.value}, encoder input ${v.values[name]}, |err| ${err} > ${halfLsb}`);
    }
    signals++;
  }
  frames++;
}
if (failures.length) {
  console.error(failures.slice(0, 20).join('\n'));
  console.error(`${failures.length} mismatches in ${frames} frames`);
  process.exit(1);
}
if (frames === 0) { console.error('no vectors read'); process.exit(1); }
console.log(`candied decoded ${frames} frames, ${signals} signals, all within half an LSB of the encoder's input`);
