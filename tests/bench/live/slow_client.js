// A client that subscribes to every channel and then stops reading (its
// socket paused): the server must skip it rather than wait for it, or
// buffer without bound. Exits when the server drops the connection.
//   node slow_client.js URL
'use strict';
const WebSocket = require('ws');
const [url] = process.argv.slice(2);
function connect(tries) {
  const ws = new WebSocket(url, ['foxglove.websocket.v1']);
  ws.on('message', (data, binary) => {
    if (binary) return;
    const m = JSON.parse(data.toString());
    if (m.op !== 'advertise') return;
    ws.send(JSON.stringify({ op: 'subscribe', subscriptions: m.channels.map((c) => ({ id: c.id, channelId: c.id })) }));
    setTimeout(() => { ws._socket.pause(); console.log('slow client: subscribed to every channel, reading no more'); }, 10);
  });
  ws.on('error', () => { if (tries > 0) setTimeout(() => connect(tries - 1), 50); });
  ws.on('close', () => process.exit(0));
}
connect(200);
setTimeout(() => process.exit(0), 120000);
