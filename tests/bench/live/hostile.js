// Hostile and malformed clients against a running `hilbench run --live`:
// each case once, in turn, then a well-behaved client that must still get
// its messages. What the server must do with each is in live.hpp; the
// shell test then reads the counts from summary.json.
//   node hostile.js URL
'use strict';
const WebSocket = require('ws');
const SUB = 'foxglove.websocket.v1';
const [url] = process.argv.slice(2);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Opens a protocol connection and waits for the server's advertise.
function open(protocols = [SUB]) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, protocols, { maxPayload: 1 << 30 });
    const statuses = [];
    ws.on('message', (data, binary) => {
      if (binary) return;
      const m = JSON.parse(data.toString());
      if (m.op === 'status') statuses.push(m);
      if (m.op === 'advertise') resolve({ ws, statuses, channels: m.channels });
    });
    ws.on('error', reject);
    ws.on('unexpected-response', (req, res) => reject(new Error(`HTTP ${res.statusCode}`)));
  });
}
const closed = (ws) => new Promise((r) => { if (ws.readyState === WebSocket.CLOSED) r(); else ws.on('close', (code) => r(code)); });

async function expectStatus(name, send) {
  const c = await open();
  c.ws.send(send);
  for (let i = 0; i < 100 && c.statuses.length === 0; i++) await sleep(20);
  c.ws.close();
  if (c.statuses.length === 0 || c.statuses[0].level !== 2) throw new Error(`${name}: no error status (${JSON.stringify(c.statuses)})`);
  console.log(`ok   ${name}: status error "${c.statuses[0].message}"`);
}

(async () => {
  for (let i = 0; i < 200; i++) {  // the bench may not be listening yet
    try { (await open()).ws.close(); break; } catch (e) { await sleep(50); }
  }
  await expectStatus('bad JSON', '{"op": "subscribe", ');
  await expectStatus('a JSON array', '[1, 2, 3]');
  await expectStatus('an unknown op', JSON.stringify({ op: 'callService', id: 1 }));
  await expectStatus('a subscribe to channel 999', JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 1, channelId: 999 }] }));
  await expectStatus('a binary message', Buffer.from([1, 0, 0, 0, 0]));
  // 100 MB in one frame: the server closes the connection (1009, message too big).
  {
    const c = await open();
    const done = closed(c.ws);
    c.ws.send(Buffer.alloc(100 * 1024 * 1024, 0x41), { binary: false });
    const code = await done;
    console.log(`ok   a 100 MB frame: the connection closed (code ${code})`);
  }
  // No foxglove subprotocol: the handshake is refused.
  try {
    await open(['not-foxglove']);
    throw new Error('a handshake without the subprotocol was accepted');
  } catch (e) {
    if (e.message.startsWith('a handshake')) throw e;
    console.log(`ok   a handshake without foxglove.websocket.v1: refused (${e.message})`);
  }
  // A flood: 40 connections at once; past the server's limit they are refused.
  const flood = await Promise.allSettled([...Array(40).keys()].map(() => open()));
  const accepted = flood.filter((r) => r.status === 'fulfilled');
  const refused = flood.filter((r) => r.status === 'rejected');
  for (const r of accepted) r.value.ws.close();
  if (refused.length === 0) throw new Error('40 connections at once: none refused');
  console.log(`ok   40 connections at once: ${accepted.length} accepted, ${refused.length} refused (${refused[0].reason.message})`);
  await Promise.all(accepted.map((r) => closed(r.value.ws)));
  // After all that, a proper client still gets its messages.
  const c = await open();
  const att = c.channels.find((ch) => ch.topic === '/attitude');
  let got = 0;
  c.ws.on('message', (data, binary) => { if (binary && data[0] === 1) got++; });
  c.ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 7, channelId: att.id }] }));
  for (let i = 0; i < 250 && got < 10; i++) await sleep(20);
  c.ws.close();
  if (got < 10) throw new Error(`a proper client after the hostile ones got ${got} messages`);
  console.log(`ok   a proper client afterwards: ${got} /attitude messages`);
  process.exit(0);
})().catch((e) => { console.error(`FAIL ${e.message}`); process.exit(1); });
