// A Foxglove WebSocket client (@foxglove/ws-protocol's FoxgloveClient over
// the `ws` package, both from npm) that watches a hilbench run: it
// subscribes to every advertised channel and keeps every message until the
// server closes the connection at the run's end, then writes them by topic.
//   node live_client.js URL DUMP.json [TIMEOUT_S [RUN_DIR]]
// With RUN_DIR it then waits for the run's final summary.json and compares
// what it received with the run's outputs (live_compare.js): one node
// process instead of two, which counts in the emulated VM.
'use strict';
const fs = require('fs');
const WebSocket = require('ws');
const { FoxgloveClient } = require('@foxglove/ws-protocol');

const [url, dump, timeoutArg, runDir] = process.argv.slice(2);
const deadline = Date.now() + 1000 * Number(timeoutArg || 120);
const decoder = new TextDecoder();

function connect() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const byTopic = {};
  const topics = new Map();
  let info = null;
  let opened = false;
  client.on('open', () => { opened = true; });
  client.on('serverInfo', (i) => { info = i; });
  client.on('advertise', (channels) => {
    for (const c of channels) {
      JSON.parse(c.schema);  // every advertised schema is JSON (a JSON Schema)
      const sub = client.subscribe(c.id);
      topics.set(sub, c.topic);
      byTopic[c.topic] = [];
    }
  });
  client.on('message', ({ subscriptionId, timestamp, data }) => {
    const m = JSON.parse(decoder.decode(data));
    m.__timestamp_ns = timestamp.toString();
    byTopic[topics.get(subscriptionId)].push(m);
  });
  client.on('error', () => {});
  client.on('close', () => {
    if (!opened) {
      if (Date.now() > deadline) { console.error(`live client: could not connect to ${url}`); process.exit(1); }
      setTimeout(connect, 50);  // the bench is not listening yet
      return;
    }
    const received = { serverInfo: info, byTopic };
    fs.writeFileSync(dump, JSON.stringify(received));
    const counts = Object.entries(byTopic).map(([t, v]) => `${t} ${v.length}`).join(', ');
    console.log(`live client: ${counts}`);
    if (!runDir) process.exit(0);
    // The bench writes its final summary.json after it has closed the clients.
    const waitSummary = () => {
      let v = 'incomplete';
      try { v = JSON.parse(fs.readFileSync(`${runDir}/summary.json`, 'utf8')).verdict; } catch (e) { /* being written */ }
      if (v !== 'incomplete') {
        process.exit(require('./live_compare.js').compareLive(received, runDir) ? 0 : 1);
      }
      if (Date.now() > deadline) { console.error('live client: the run never wrote its final summary.json'); process.exit(1); }
      setTimeout(waitSummary, 50);
    };
    waitSummary();
  });
}
connect();
