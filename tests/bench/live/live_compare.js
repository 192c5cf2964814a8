// Compares what live_client.js received with the run's own outputs: every
// channel's message count and values against signals.csv and bus.log
// (../mcap/compare.js), the verdict message against summary.json, and the
// message timestamps against the simulated time.
//   node live_compare.js DUMP.json RUN_DIR   (or compareLive(dump, dir) from live_client.js)
'use strict';
const fs = require('fs');
const { compare } = require('../mcap/compare.js');

function compareLive(dump, dir) {
const failures = [];
const fail = (d, what) => failures.push(`${d}: ${what}`);
const byTopic = new Map(Object.entries(dump.byTopic));
if (!dump.serverInfo || dump.serverInfo.name !== 'hilbench') fail(dir, `serverInfo ${JSON.stringify(dump.serverInfo)}`);
const r = compare(dir, byTopic, true, fail);
const summary = JSON.parse(fs.readFileSync(`${dir}/summary.json`, 'utf8'));
const verdict = byTopic.get('/verdict') || [];
if (verdict.length !== 1 || verdict[0].verdict !== summary.verdict) fail(dir, `/verdict ${JSON.stringify(verdict)} against ${summary.verdict}`);
for (const m of byTopic.get('/attitude') || []) {
  if (BigInt(m.__timestamp_ns) !== BigInt(Math.round(m.t_s * 1e9))) { fail(dir, `timestamp ${m.__timestamp_ns} for t_s ${m.t_s}`); break; }
}
const live = summary.telemetry && summary.telemetry.live;
if (!live || live.connections < 1 || live.dropped_queue_full !== 0 || live.dropped_slow_client !== 0) {
  fail(dir, `summary.json telemetry.live ${JSON.stringify(live)}`);
}
if (failures.length) { console.error(failures.slice(0, 20).join('\n')); return false; }
console.log(`live: ${r.rows} rows and ${r.frames} frames as received equal signals.csv and bus.log (${r.values} values), ` +
            `verdict ${summary.verdict}; server sent ${live.messages_sent} messages, dropped none`);
return true;
}

module.exports = { compareLive };
if (require.main === module) {
  const [dumpPath, dir] = process.argv.slice(2);
  process.exit(compareLive(JSON.parse(fs.readFileSync(dumpPath, 'utf8')), dir) ? 0 : 1);
}
