// What the browser test stands on: a drm1-server child process on free loopback ports, and a
// JSON-lines client of its TCP port (the test's admin: warp, history, the mission's events).
// Every wait has a deadline and says what it waited for.

import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const ADMIN_TOKEN = 'browser-test-admin';

/// A loopback port nothing listens on now (`--http-port` takes no 0).
export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

/// Resolves once `check()` returns something truthy; rejects after `timeoutMs` with `what`.
export function waitUntil(check, timeoutMs, what, { everyMs = 50 } = {}) {
  return new Promise((resolve, reject) => {
    const deadline = Date.now() + timeoutMs;
    const poll = () => {
      const value = check();
      if (value) return resolve(value);
      if (Date.now() > deadline) return reject(new Error(`timed out after ${timeoutMs} ms waiting for ${what}`));
      setTimeout(poll, everyMs);
    };
    poll();
  });
}

export class ServerProcess {
  /// Starts `binary serve` on the scenario with the HTTP port and the web root.
  static async start({ binary, scenario, webRoot, extraArgs = [] }) {
    const dir = mkdtempSync(join(tmpdir(), 'drm1-browser-'));
    const tokenFile = join(dir, 'admin-token');
    writeFileSync(tokenFile, `${ADMIN_TOKEN}\n`);
    const httpPort = await freePort();
    const args = [
      'serve', '--scenario', scenario, '--port', '0', '--port-file', join(dir, 'port'),
      '--http-port', String(httpPort), '--http-port-file', join(dir, 'http-port'),
      '--web-root', webRoot, '--state-dir', join(dir, 'state'), '--admin-token-file', tokenFile,
      '--autosave', '0', ...extraArgs
    ];
    const child = spawn(binary, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    const server = new ServerProcess(child, dir);
    child.stdout.on('data', (d) => server.output.push(String(d)));
    child.stderr.on('data', (d) => server.output.push(String(d)));
    const portFile = join(dir, 'port');
    const httpPortFile = join(dir, 'http-port');
    await waitUntil(() => server.exited || (existsSync(portFile) && existsSync(httpPortFile)), 15000, 'the server\'s port files');
    if (server.exited) throw new Error(`drm1-server exited at start:\n${server.output.join('')}`);
    server.port = Number(readFileSync(portFile, 'utf8'));
    server.httpPort = Number(readFileSync(httpPortFile, 'utf8'));
    return server;
  }

  constructor(child, dir) {
    this.child = child;
    this.dir = dir;
    this.output = [];
    this.exited = false;
    this.exit = new Promise((resolve) => child.on('exit', (code, signal) => {
      this.exited = true;
      resolve({ code, signal });
    }));
  }

  get url() {
    return `http://127.0.0.1:${this.httpPort}/`;
  }

  /// SIGTERM, and SIGKILL if it has not gone in 10 s; then its folder goes.
  async stop() {
    if (!this.exited) {
      this.child.kill('SIGTERM');
      const timer = setTimeout(() => this.child.kill('SIGKILL'), 10000);
      await this.exit;
      clearTimeout(timer);
    }
    rmSync(this.dir, { recursive: true, force: true });
  }
}

/// A client of the TCP port: requests with ids, and every other message kept for waitFor.
export class LineClient {
  static connect(port) {
    return new Promise((resolve, reject) => {
      const socket = net.connect(port, '127.0.0.1', () => resolve(new LineClient(socket)));
      socket.once('error', reject);
    });
  }

  constructor(socket) {
    this.socket = socket;
    this.buffer = '';
    this.nextId = 1;
    this.pending = new Map();
    this.waiters = new Set();
    this.latestState = null;
    socket.setEncoding('utf8');
    socket.on('data', (chunk) => {
      this.buffer += chunk;
      for (let i; (i = this.buffer.indexOf('\n')) >= 0;) {
        const message = JSON.parse(this.buffer.slice(0, i));
        this.buffer = this.buffer.slice(i + 1);
        this.receive(message);
      }
    });
  }

  receive(message) {
    const pending = message.id !== undefined && this.pending.get(message.id);
    if (pending) {
      this.pending.delete(message.id);
      pending(message);
      return;
    }
    if (message.type === 'state') this.latestState = message;
    for (const w of this.waiters) {
      if (w.predicate(message)) {
        this.waiters.delete(w);
        w.resolve(message);
      }
    }
  }

  request(message, timeoutMs = 15000) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`no reply to ${message.type} in ${timeoutMs} ms`)), timeoutMs);
      this.pending.set(id, (reply) => {
        clearTimeout(timer);
        resolve(reply);
      });
      this.socket.write(`${JSON.stringify({ ...message, id })}\n`);
    });
  }

  /// The first message from now on for which `predicate` holds.
  waitFor(predicate, timeoutMs, what) {
    return new Promise((resolve, reject) => {
      const waiter = { predicate, resolve };
      const timer = setTimeout(() => {
        this.waiters.delete(waiter);
        reject(new Error(`timed out after ${timeoutMs} ms waiting for ${what}`));
      }, timeoutMs);
      waiter.resolve = (m) => {
        clearTimeout(timer);
        resolve(m);
      };
      this.waiters.add(waiter);
    });
  }

  close() {
    this.socket.end();
  }
}
