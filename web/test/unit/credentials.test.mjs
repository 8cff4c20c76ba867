// A server with a users file: the first hello is refused with bad_token, the application asks
// for a name and token, says hello again with them (no role: the file gives it), and sends them
// as HTTP Basic on its GETs. A server without users sees no change.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Drm1Connection, basicAuthorization } from '../../src/connection.js';
import { MissionModel } from '../../src/mission.js';

/// A users server in a box: only alice with token T is welcome.
function usersServer() {
  const sockets = [];
  class FakeSocket {
    constructor(url) {
      this.url = url;
      this.sent = [];
      this.closed = false;
      sockets.push(this);
      queueMicrotask(() => this.onopen());
    }
    send(text) {
      const m = JSON.parse(text);
      this.sent.push(m);
      let reply = { type: 'ok', id: m.id };
      if (m.type === 'hello') {
        reply = m.name === 'alice' && m.token === 'T'
          ? { type: 'welcome', id: m.id, session: 's', mission: 'main', role: 'pilot', claims: [] }
          : { type: 'error', id: m.id, code: 'bad_token', message: "this server admits its users only: give 'token'" };
      } else if (m.type === 'list') {
        reply = { type: 'ok', id: m.id, vessels: [], bases: [] };
      }
      queueMicrotask(() => this.onmessage({ data: JSON.stringify(reply) }));
    }
    close() {
      this.closed = true;
      queueMicrotask(() => this.onclose());
    }
  }
  return { sockets, FakeSocket };
}

test('without credentials nothing changes: a pilot hello with no token, no Authorization', async () => {
  const { sockets, FakeSocket } = usersServer();
  const c = new Drm1Connection('ws://x/ws', { name: 'mc', WebSocketImpl: FakeSocket });
  await assert.rejects(c.connect(), (e) => e.code === 'bad_token');
  assert.deepEqual(sockets[0].sent[0], { type: 'hello', protocol: 1, name: 'mc', role: 'pilot', id: 1 });
  assert.equal(c.authorization(), null);
  // A refused hello closes the socket and is not tried again on its own.
  await new Promise((resolve) => setTimeout(resolve, 1200));
  assert.equal(sockets.length, 1);
  assert.ok(sockets[0].closed);
});

test("a user's name and token go in hello (the role is the file's) and as HTTP Basic", async () => {
  const { sockets, FakeSocket } = usersServer();
  const c = new Drm1Connection('ws://x/ws', { WebSocketImpl: FakeSocket });
  c.useCredentials('alice', 'T');
  const welcome = await c.connect();
  assert.equal(welcome.type, 'welcome');
  assert.deepEqual(sockets[0].sent[0], { type: 'hello', protocol: 1, name: 'alice', token: 'T', id: 1 });
  assert.equal(c.authorization(), `Basic ${Buffer.from('alice:T').toString('base64')}`);
  assert.equal(basicAuthorization('zoë', 'x'), `Basic ${Buffer.from('zoë:x', 'utf8').toString('base64')}`);
  c.close();
});

test('the mission asks for credentials until the server takes them, then GETs with them', async () => {
  const { sockets, FakeSocket } = usersServer();
  const asked = [];
  const answers = [{ name: 'alice', token: 'wrong' }, { name: 'alice', token: 'T' }];
  const fetched = [];
  const fetchImpl = async (url, init) => {
    fetched.push({ url, init });
    return { ok: true, status: 200, headers: new Map(), json: async () => [] };
  };
  const mission = new MissionModel(new Drm1Connection('ws://x/ws', { name: 'mc', WebSocketImpl: FakeSocket }), { fetchImpl });
  await mission.start({ askCredentials: async (message) => { asked.push(message); return answers.shift(); } });
  assert.equal(asked.length, 2);
  assert.match(asked[0], /users only/);
  assert.equal(sockets.length, 3);
  assert.equal(sockets[2].sent[0].token, 'T');
  await mission.history('cargo_lander1', 'alt_m', 0, 10);
  assert.equal(fetched[0].init.headers.Authorization, `Basic ${Buffer.from('alice:T').toString('base64')}`);
  mission.connection.close();
});

test('a server without users: the mission never asks, and GETs carry no Authorization', async () => {
  const fetched = [];
  const fetchImpl = async (url, init) => {
    fetched.push({ url, init });
    return { ok: true, status: 200, headers: new Map(), json: async () => [] };
  };
  const mission = new MissionModel({ on() {}, authorization: () => null }, { fetchImpl });
  await mission.history('cargo_lander1', 'alt_m', 0, 10);
  assert.equal(fetched[0].init, undefined);
});
