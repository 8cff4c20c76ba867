// The application against a server with a users file (headless Chromium, as the landing test):
// the page's files load without credentials, the app asks for a name and token, a wrong token
// is refused and asked again, the right one opens the mission (hello over /ws), and its GETs of
// /history and /render carry the user's HTTP Basic credentials. A short test: no landing.
//
//   DRM1_SERVER_BINARY=../build/release/server/drm1-server node test/browser/users.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { ServerProcess } from './harness.mjs';

const web = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const source = resolve(web, '..');
const BINARY = process.env.DRM1_SERVER_BINARY ?? join(source, 'build/release/server/drm1-server');
const WEB_ROOT = process.env.DRM1_WEB_ROOT ?? join(web, 'build');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const SCENARIO = join(source, 'scenarios/deorbit-autopilot.scn');
const LANDER = 'cargo_lander1';
const SECOND = 1000;

test('a server with users: the app asks for a name and token and uses them', { timeout: 120 * SECOND }, async (t) => {
  for (const [what, path] of [['drm1-server', BINARY], ['the built web app (make web)', join(WEB_ROOT, 'index.html')],
    ['Chromium (Debian package chromium)', CHROMIUM]]) {
    assert.ok(existsSync(path), `${what} is missing: ${path}`);
  }
  const dir = mkdtempSync(join(tmpdir(), 'drm1-browser-users-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const usersFile = join(dir, 'users');
  const token = execFileSync(BINARY, ['user-add', '--users-file', usersFile, '--name', 'flight', '--role', 'pilot'],
    { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
  const server = await ServerProcess.start({ binary: BINARY, scenario: SCENARIO, webRoot: WEB_ROOT, extraArgs: ['--users-file', usersFile] });
  t.after(() => server.stop());

  // The server's own answer to a stranger, for the record.
  const stranger = await fetch(`${server.url}history?vessel=${LANDER}&field=alt_m&start=0&end=1`);
  assert.equal(stranger.status, 401);
  assert.equal(stranger.headers.get('www-authenticate'), 'Basic realm="drm1"');

  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-dev-shm-usage']
  });
  t.after(() => browser.close());
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  page.setDefaultTimeout(30 * SECOND);
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(server.url);

  const login = async (name, secret) => {
    const form = page.locator('form.drm1-login');
    await form.waitFor();
    await form.locator('input[name="name"]').fill(name);
    await form.locator('input[name="token"]').fill(secret);
    await form.locator('button[type="submit"]').click();
  };
  await login('flight', 'not-the-token');
  // Refused: the form again, saying why.
  await page.locator('form.drm1-login .drm1-login-why', { hasText: 'no user' }).waitFor();
  await login('flight', token);

  const mission = page.locator('.c-tree__item', { hasText: 'DRM1 mission main' }).first();
  await mission.waitFor();
  assert.equal(await page.evaluate(() => globalThis.drm1.mission.connection.welcome.role), 'pilot');
  // /history as the plots ask it, with the user's credentials.
  const samples = await page.evaluate((lander) => globalThis.drm1.mission.history(lander, 'alt_m', 0, 5), LANDER);
  assert.ok(Array.isArray(samples), JSON.stringify(samples));
  // /render in the picture view.
  await page.goto(`${server.url}#/browse/drm1:mission/drm1:vessel~${LANDER}/drm1:picture~${LANDER}`);
  await page.waitForFunction(() => document.querySelector('.drm1-picture-img')?.naturalWidth === 640, null, { timeout: 60 * SECOND });
  assert.deepEqual(pageErrors, [], 'no errors in the page');
});
