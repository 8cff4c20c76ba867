// The mission as the browser knows it: the vessels and bases (`list`), the newest record of
// each vessel (the `state` stream), the history's epoch, and who listens for changes.

import { mjdToUtcMs } from './time.js';

export const STATE_RATE_HZ = 5;

export class MissionModel {
  constructor(connection, { rateHz = STATE_RATE_HZ, fetchImpl } = {}) {
    this.connection = connection;
    this.rateHz = rateHz;
    this.fetch = fetchImpl ?? globalThis.fetch.bind(globalThis);
    this.name = 'main';
    this.vessels = [];  // the `list` reply's vessels
    this.bases = [];
    this.records = new Map();  // name -> newest record
    this.epochMjd = null;
    this.lastState = null;
    this.stateListeners = new Set();
  }

  /// Connects, reads the mission's vessels, bases, records and history epoch, and subscribes.
  /// A server that admits its users only refuses the first hello with `bad_token`: then
  /// `askCredentials(message)` (when given) resolves with a user's `{ name, token }` and hello is
  /// said again with them, until the server takes them.
  async start({ askCredentials } = {}) {
    this.connection.on('state', (state) => this.receiveState(state));
    this.connection.on('event', (event) => {
      if (event.event === 'created' || event.event === 'deleted') this.refreshList();
    });
    let welcome;
    for (;;) {
      try {
        welcome = await this.connection.connect();
        break;
      } catch (e) {
        if (!askCredentials || (e.code !== 'bad_token' && e.code !== 'forbidden')) throw e;
        const { name, token } = await askCredentials(e.message);
        this.connection.useCredentials(name, token);
      }
    }
    this.name = welcome.mission;
    await this.refreshList();
    const snapshot = await this.connection.request({ type: 'snapshot' });
    if (snapshot.type === 'ok') this.receiveState(snapshot);
    await this.readEpoch();
    await this.connection.subscribe({ vessels: ['*'], rate: this.rateHz });
    return this;
  }

  async refreshList() {
    const list = await this.connection.request({ type: 'list' });
    if (list.type !== 'ok') return;
    this.vessels = list.vessels;
    this.bases = list.bases;
  }

  async readEpoch() {
    const first = this.vessels[0]?.name;
    if (!first) return;
    const reply = await this.connection.request({
      type: 'history', vessel: first, field: 'alt_m', start: 0, end: 0
    });
    if (reply.type === 'ok') this.epochMjd = reply.epoch_mjd;
  }

  receiveState(state) {
    for (const record of state.vessels ?? []) this.records.set(record.name, record);
    this.lastState = state;
    const utc = mjdToUtcMs(state.mjd);
    for (const fn of this.stateListeners) fn(state, utc);
  }

  /// Calls fn(state, utcMs) for each state from now on; returns the unsubscribe function.
  onState(fn) {
    this.stateListeners.add(fn);
    return () => this.stateListeners.delete(fn);
  }

  vessel(name) {
    return this.vessels.find((v) => v.name === name);
  }

  record(name) {
    return this.records.get(name);
  }

  nowUtcMs() {
    return this.lastState ? mjdToUtcMs(this.lastState.mjd) : Date.now();
  }

  /// GET one of the server's routes, with the user's credentials where the server has users.
  get(path) {
    const authorization = this.connection.authorization?.();
    return authorization ? this.fetch(path, { headers: { Authorization: authorization } }) : this.fetch(path);
  }

  /// GET /history for one field of one vessel between two history seconds: [{t, value}].
  async history(vessel, field, start, end) {
    const query = new URLSearchParams({ vessel, field, start: String(start), end: String(end), mission: this.name });
    const response = await this.get(`/history?${query}`);
    if (response.status === 404) return [];
    if (!response.ok) {
      const error = await response.json().catch(() => ({}));
      throw new Error(`/history: ${response.status} ${error.code ?? ''} ${error.message ?? ''}`);
    }
    const epoch = Number(response.headers.get('X-DRM1-Epoch-MJD'));
    if (Number.isFinite(epoch)) this.epochMjd = epoch;
    return response.json();
  }
}
