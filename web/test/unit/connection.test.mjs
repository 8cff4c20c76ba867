// The /ws session: hello first, replies matched by id, streamed messages to listeners, and a
// dropped connection opened again with hello.resume and the subscription sent again.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Drm1Connection, defaultWebSocketUrl } from '../../src/connection.js';

/// A server in a box: answers hello with a welcome, subscribe and others with ok.
function fakeServer() {
  const sockets = [];
  class FakeSocket {
    constructor(url) {
      this.url = url;
      this.sent = [];
      sockets.push(this);
      queueMicrotask(() => this.onopen());
    }
    send(text) {
      const m = JSON.parse(text);
      this.sent.push(m);
      const reply = m.type === 'hello'
        ? { type: 'welcome', id: m.id, session: `s${sockets.length}`, mission: 'main', claims: m.resume ? ['cargo_lander1'] : [] }
        : { type: 'ok', id: m.id };
      if (m.id !== undefined) queueMicrotask(() => this.onmessage({ data: JSON.stringify(reply) }));
    }
    close() {
      this.onclose();
    }
  }
  return { sockets, FakeSocket };
}

test('the WebSocket address follows the page', () => {
  assert.equal(defaultWebSocketUrl({ protocol: 'http:', host: '127.0.0.1:8080' }), 'ws://127.0.0.1:8080/ws');
  assert.equal(defaultWebSocketUrl({ protocol: 'https:', host: 'mc.example' }), 'wss://mc.example/ws');
});

test('hello, requests by id, and streamed messages by type', async () => {
  const { sockets, FakeSocket } = fakeServer();
  const c = new Drm1Connection('ws://x/ws', { name: 'mc', WebSocketImpl: FakeSocket });
  const welcome = await c.connect();
  assert.equal(welcome.type, 'welcome');
  assert.deepEqual(sockets[0].sent[0], { type: 'hello', protocol: 1, name: 'mc', role: 'pilot', id: 1 });
  const reply = await c.request({ type: 'list' });
  assert.equal(reply.id, 2);
  const states = [];
  c.on('state', (s) => states.push(s.tick));
  sockets[0].onmessage({ data: JSON.stringify({ type: 'state', tick: 7 }) });
  sockets[0].onmessage({ data: 'not json' });
  assert.deepEqual(states, [7]);
  c.close();
});

test('after a drop the session resumes, its claims come back and the subscription is sent again', async () => {
  const { sockets, FakeSocket } = fakeServer();
  const c = new Drm1Connection('ws://x/ws', { WebSocketImpl: FakeSocket });
  await c.connect();
  await c.subscribe({ vessels: ['*'], rate: 5 });
  const again = new Promise((resolve) => c.on('welcome', resolve));
  sockets[0].onclose();  // the server went away
  const welcome = await again;
  assert.equal(sockets.length, 2);
  assert.equal(sockets[1].sent[0].resume, 's1');
  assert.deepEqual(welcome.claims, ['cargo_lander1']);
  assert.deepEqual(sockets[1].sent[1], { type: 'subscribe', vessels: ['*'], rate: 5 });
  c.close();
});
