// One session with the mission server over `/ws`: the TCP protocol, one JSON message per text
// frame. Requests carry an `id` and resolve with the reply carrying it (an `error` reply
// resolves too: callers show its code); streamed messages (`state`, `event`, `key_applied`,
// `notice`, `disconnect`) go to listeners by type. A dropped connection is opened again with
// `hello.resume`, so the claims come back, and the subscription is sent again. A server with a
// users file wants a user's name and token: `useCredentials` puts them in `hello` and gives the
// HTTP Basic header that /history and /render then need (`authorization()`).

const RECONNECT_MS = 1000;
const REQUEST_TIMEOUT_MS = 30000;

export function defaultWebSocketUrl(location = globalThis.location) {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}/ws`;
}

/// `Basic base64(name:token)` (UTF-8, as the server reads it).
export function basicAuthorization(name, token) {
  let bytes = '';
  for (const b of new TextEncoder().encode(`${name}:${token}`)) bytes += String.fromCharCode(b);
  return `Basic ${btoa(bytes)}`;
}

export class Drm1Connection {
  constructor(url, { name = 'mission-control', role = 'pilot', token, WebSocketImpl } = {}) {
    this.url = url;
    this.name = name;
    this.role = role;
    this.token = token;
    this.WebSocketImpl = WebSocketImpl ?? globalThis.WebSocket;
    this.nextId = 1;
    this.pending = new Map();
    this.listeners = new Map();
    this.session = null;
    this.welcome = null;
    this.subscription = null;
    this.socket = null;
    this.closedByUs = false;
  }

  /// Opens the socket and says hello; resolves with the `welcome`.
  connect() {
    this.closedByUs = false;
    return new Promise((resolve, reject) => {
      const socket = new this.WebSocketImpl(this.url);
      this.socket = socket;
      socket.onopen = async () => {
        const hello = { type: 'hello', protocol: 1, name: this.name };
        if (this.role) hello.role = this.role;
        if (this.token !== undefined) hello.token = this.token;
        if (this.session) hello.resume = this.session;
        let welcome = await this.request(hello);
        if (welcome.type === 'error' && hello.resume) {
          delete hello.resume;  // the claims' grace ran out: start afresh
          welcome = await this.request(hello);
        }
        if (welcome.type !== 'welcome') {
          // Refused (a users server without the right token, a full one): no retrying on our own.
          const error = new Error(`hello refused: ${welcome.code}: ${welcome.message}`);
          error.code = welcome.code;
          this.closedByUs = true;
          socket.close();
          reject(error);
          return;
        }
        this.session = welcome.session;
        this.welcome = welcome;
        if (this.subscription) this.send(this.subscription);
        this.emit('welcome', welcome);
        resolve(welcome);
      };
      socket.onmessage = (e) => this.receive(e.data);
      socket.onerror = () => {};
      socket.onclose = () => {
        for (const [, p] of this.pending) p.resolve({ type: 'error', code: 'closed', message: 'the connection closed' });
        this.pending.clear();
        this.emit('closed', {});
        if (!this.welcome) reject(new Error(`cannot reach ${this.url}`));
        if (!this.closedByUs) setTimeout(() => this.connect().catch(() => {}), RECONNECT_MS);
      };
    });
  }

  /// A user of a server with a users file: its name and token from now on (the role is the one
  /// the file gives it).
  useCredentials(name, token) {
    this.name = name;
    this.token = token;
    this.role = undefined;
    this.session = null;
  }

  /// The Authorization header for the HTTP routes, or null when no token is used.
  authorization() {
    return this.token === undefined ? null : basicAuthorization(this.name, this.token);
  }

  close() {
    this.closedByUs = true;
    this.socket?.close();
  }

  send(message) {
    this.socket.send(JSON.stringify(message));
  }

  /// Sends `message` with a fresh id; resolves with its reply (`ok`, `error`, `welcome`...).
  request(message) {
    const id = this.nextId++;
    return new Promise((resolve) => {
      const timer = setTimeout(() => {
        this.pending.delete(id);
        resolve({ type: 'error', id, code: 'timeout', message: 'no reply in time' });
      }, REQUEST_TIMEOUT_MS);
      this.pending.set(id, {
        resolve: (reply) => {
          clearTimeout(timer);
          resolve(reply);
        }
      });
      this.send({ ...message, id });
    });
  }

  /// The subscription the session keeps (sent again after a reconnect).
  subscribe(message) {
    this.subscription = { type: 'subscribe', ...message };
    return this.request(this.subscription);
  }

  on(type, fn) {
    if (!this.listeners.has(type)) this.listeners.set(type, new Set());
    this.listeners.get(type).add(fn);
    return () => this.listeners.get(type).delete(fn);
  }

  emit(type, message) {
    for (const fn of this.listeners.get(type) ?? []) fn(message);
  }

  receive(text) {
    let message;
    try {
      message = JSON.parse(text);
    } catch {
      return;
    }
    const pending = message.id !== undefined ? this.pending.get(message.id) : undefined;
    if (pending) {
      this.pending.delete(message.id);
      pending.resolve(message);
      return;
    }
    this.emit(message.type, message);
  }
}
