// Compares a run's telemetry messages, by topic, with the same run's
// signals.csv and bus.log: message counts per channel, every value, every
// frame. Shared by the MCAP checker (check_mcap.js) and the live client
// test (tests/bench/live/).
'use strict';
const fs = require('fs');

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

function compare(dir, byTopic, complete, fail) {
  let reported = 0;
  const failOnce = (d, what) => { if (reported++ < 20) fail(d, what); };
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
          failOnce(dir, `${topic}[${i}].${f} = ${msgs[i][f]}, signals.csv ${csv.rows[i][cols[k]]}`);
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
        if (!same(msgs[i][key][k], csv.rows[i][c])) {
          failOnce(dir, `${topic}[${i}][${k}] = ${msgs[i][key][k]}, signals.csv ${csv.rows[i][c]}`);
        }
        values++;
      });
    }
  }
  values += compareDerived(dir, byTopic, att, complete, failOnce);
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


// The channels signals.csv does not hold: /timing's deadline flags against
// summary.json's count, /sensors aligned with the periods, and /checks on
// its 0.1 s grid ending in summary.json's check values.
function compareDerived(dir, byTopic, att, complete, fail) {
  const summaryPath = `${dir}/summary.json`;
  if (!complete || !fs.existsSync(summaryPath)) return 0;
  const summary = JSON.parse(fs.readFileSync(summaryPath, 'utf8'));
  // An interrupted run's summary.json holds neither checks nor final counts.
  const finished = summary.verdict !== 'incomplete';
  let values = 0;
  const timing = byTopic.get('/timing') || [];
  let flagged = 0;
  timing.forEach((m, i) => {
    if (m.deadline_missed) flagged++;
    if (m.deadline_misses !== flagged) fail(dir, `/timing[${i}].deadline_misses ${m.deadline_misses}, ${flagged} flagged so far`);
    values += 2;
  });
  const misses = summary.metrics ? summary.metrics.deadline_misses : undefined;
  // A run that ended early may count a miss in the period it stopped in,
  // which has no row.
  const counted = timing.length > 0 ? timing[timing.length - 1].deadline_misses : 0;
  if (finished && (summary.cause ? counted > misses : counted !== misses)) {
    fail(dir, `/timing counts ${counted} deadline misses, summary.json ${misses}`);
  }
  const sensors = byTopic.get('/sensors') || [];
  if (sensors.length > 0) {
    if (sensors.length !== att.length) fail(dir, `/sensors has ${sensors.length} messages, /attitude ${att.length}`);
    const dt = att.length > 1 ? att[1].t_s - att[0].t_s : 0;
    for (let i = 0; i < Math.min(sensors.length, att.length); i++) {
      if (Math.abs(sensors[i].t_s + dt - att[i].t_s) > 1e-9) { fail(dir, `/sensors[${i}].t_s ${sensors[i].t_s}, /attitude ${att[i].t_s}`); break; }
      values++;
    }
  }
  const checks = byTopic.get('/checks') || [];
  const dtRows = att.length > 1 ? att[1].t_s - att[0].t_s : 0.1;
  const names = finished ? (summary.checks || []).map((c) => c.name) : checks.length > 0 ? checks[0].checks.map((c) => c.name) : [];
  const lastT = att.length > 0 ? att[att.length - 1].t_s : 0;
  const grid = names.length === 0 ? 0 : Math.floor(lastT / 0.1 + 1e-6);
  if (checks.length !== grid) fail(dir, `/checks has ${checks.length} messages, ${grid} instants of 0.1 s up to t = ${lastT} s`);
  for (let i = 0; i < checks.length; i++) {
    if (JSON.stringify(checks[i].checks.map((c) => c.name)) !== JSON.stringify(names)) { fail(dir, `/checks[${i}] names differ from summary.json's checks`); break; }
    // The first period at or after each 0.1 s instant.
    const due = 0.1 * (i + 1);
    if (checks[i].t_s < due - 1e-6 || checks[i].t_s >= due + dtRows - 1e-6) { fail(dir, `/checks[${i}] at t = ${checks[i].t_s} s, not the first period after ${due} s`); break; }
  }
  const last = checks[checks.length - 1];
  // Known at the last period: the values summary.json ends with, unless the
  // end settled them (null: bus load, DroneCAN figures) or the last period
  // is off the grid.
  if (finished && last && Math.abs(last.t_s - lastT) < 1e-9) {
    last.checks.forEach((c, k) => {
      const want = summary.checks[k];
      if (c.value === null) return;
      const tol = 1e-8 * Math.max(1, Math.abs(want.value));
      if (Math.abs(c.value - want.value) > tol || c.passed !== want.passed) {
        fail(dir, `/checks at t = ${last.t_s}: ${c.name} = ${c.value} (${c.passed}), summary.json ${want.value} (${want.passed})`);
      }
      values++;
    });
  }
  return values;
}

module.exports = { compare, readCsv, readBusLog };
