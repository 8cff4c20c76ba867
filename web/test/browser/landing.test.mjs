// The mission-control application in headless Chromium (Debian's chromium, driven by
// playwright-core) against a real drm1-server landing the tutorial under time warp: the page
// loads, the tree shows cargo_lander1, the key panel claims it and presses q and u (the landing
// flies on those keys), the altitude plot gets real-time points that fall through the entry, a
// historical request for the first three minutes returns what the server stored, and the map
// shows the track ending at the base; then the event log, the HUD and a picture. Screenshots go
// to test-output/ (DRM1_SCREENSHOTS).
//
//   DRM1_SERVER_BINARY=../build/release/server/drm1-server node test/browser/landing.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { ADMIN_TOKEN, LineClient, ServerProcess } from './harness.mjs';
import { groundDistanceM } from '../../src/geo.js';
import { mjdToUtcMs } from '../../src/time.js';

const web = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const source = resolve(web, '..');
const BINARY = process.env.DRM1_SERVER_BINARY ?? join(source, 'build/release/server/drm1-server');
const WEB_ROOT = process.env.DRM1_WEB_ROOT ?? join(web, 'build');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const SHOTS = process.env.DRM1_SCREENSHOTS ?? join(web, 'test-output');
const SCENARIO = join(source, 'scenarios/deorbit-autopilot.scn');
const LANDER = 'cargo_lander1';
const BASE = 'Isidis Highlands DRM1 base';

const EARLY_WARP = 10;  // the first minutes at one history sample a mission second
const HISTORY_CHECK_S = 180;
const ENTRY_WARP = 40;  // the entry, about 1250 mission seconds, in half a minute
const ENTRY_WARP_BELOW_M = 160e3;

const SECOND = 1000;

function vesselState(state, name) {
  return state?.vessels?.find((v) => v.name === name);
}

test('mission control shows the tutorial landing', { timeout: 240 * SECOND }, async (t) => {
  for (const [what, path] of [['drm1-server', BINARY], ['the built web app (make web)', join(WEB_ROOT, 'index.html')],
    ['Chromium (Debian package chromium)', CHROMIUM]]) {
    assert.ok(existsSync(path), `${what} is missing: ${path}`);
  }
  mkdirSync(SHOTS, { recursive: true });
  const server = await ServerProcess.start({ binary: BINARY, scenario: SCENARIO, webRoot: WEB_ROOT });
  t.after(() => server.stop());
  const admin = await LineClient.connect(server.port);
  t.after(() => admin.close());
  assert.equal((await admin.request({ type: 'hello', protocol: 1, name: 'test-admin', token: ADMIN_TOKEN })).type, 'welcome');
  assert.equal((await admin.request({ type: 'warp', factor: EARLY_WARP })).type, 'ok');
  assert.equal((await admin.request({ type: 'subscribe', vessels: [LANDER], rate: 10, fields: ['alt_m', 'status'] })).type, 'ok');
  // Listened for from the start: the landing's last seconds go by while the pages are busy.
  const landing = admin.waitFor((m) => m.type === 'event' && m.vessel === LANDER && (m.event === 'touchdown' || m.event === 'crash'),
    200 * SECOND, 'the touchdown');
  landing.catch(() => {});

  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    // --disable-dev-shm-usage: a container's small /dev/shm would crash the renderer.
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-dev-shm-usage']
  });
  t.after(() => browser.close());
  const pageErrors = [];
  const open = async () => {
    const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
    page.setDefaultTimeout(30 * SECOND);
    page.on('pageerror', (e) => pageErrors.push(e.message));
    await page.goto(server.url);
    return page;
  };
  const browse = (page, ...keys) =>
    page.goto(`${server.url}#/browse/${['drm1:mission', ...keys.map((k) => `drm1:${k}`)].join('/')}`);

  // The page loads and the tree shows the lander under the mission.
  const pilot = await open();
  const mission = pilot.locator('.c-tree__item', { hasText: 'DRM1 mission main' }).first();
  await mission.waitFor();
  await mission.locator('.c-disclosure-triangle').click();
  await pilot.locator('.c-tree__item__name', { hasText: new RegExp(`^${LANDER}$`) }).first().waitFor();

  // The key panel: claim, then q (the deorbit program) and u (the autopilot), each applied.
  await browse(pilot, `vessel~${LANDER}`, `keys~${LANDER}`);
  await pilot.locator('.drm1-key[data-key="q"]').waitFor();
  await pilot.locator('.drm1-claim').click();
  await pilot.locator('[data-claim="claim"][data-ok="true"]').waitFor();
  for (const key of ['q', 'u']) {
    await pilot.locator(`.drm1-key[data-key="${key}"]`).click();
    const applied = pilot.locator(`.drm1-key-applied[data-key="${key}"]`);
    await applied.waitFor();
    assert.equal(await applied.getAttribute('data-accepted'), 'true', await applied.textContent());
  }
  const owner = (await admin.request({ type: 'list' })).vessels.find((v) => v.name === LANDER).owner;
  assert.match(owner, /^mission-control-/, 'the browser owns the lander');
  await pilot.screenshot({ path: join(SHOTS, 'mission-control-keys.png') });

  // The altitude plot, open through the whole landing on its own page.
  const plot = await open();
  await browse(plot, `vessel~${LANDER}`, `tlm~${LANDER}~alt_m`);
  await plot.locator('.gl-plot canvas').first().waitFor();
  // The map on the pilot's page.
  await browse(pilot, 'map');
  await pilot.locator(`.drm1-vessel[data-vessel="${LANDER}"]`).first().waitFor();

  // History: the first three minutes, asked by the page as a plot asks, and over TCP.
  await admin.waitFor((m) => m.type === 'state' && m.t > HISTORY_CHECK_S + 2, 60 * SECOND, `mission time ${HISTORY_CHECK_S} s`);
  const stored = await admin.request({ type: 'history', vessel: LANDER, field: 'alt_m', start: 0, end: HISTORY_CHECK_S });
  assert.equal(stored.type, 'ok');
  const fromPage = await plot.evaluate(async ({ key, startMs, endMs }) => {
    const o = await globalThis.openmct.objects.get({ namespace: 'drm1', key });
    return globalThis.openmct.telemetry.request(o, { start: startMs, end: endMs });
  }, { key: `tlm~${LANDER}~alt_m`, startMs: mjdToUtcMs(stored.epoch_mjd), endMs: mjdToUtcMs(stored.epoch_mjd) + HISTORY_CHECK_S * SECOND });
  assert.ok(stored.samples.length >= HISTORY_CHECK_S - 5, `one sample a second: ${stored.samples.length}`);
  assert.equal(fromPage.length, stored.samples.length, 'the page got every stored sample');
  fromPage.forEach((d, i) => {
    assert.equal(d.value, stored.samples[i].value);
    assert.ok(Math.abs(d.utc - mjdToUtcMs(stored.epoch_mjd) - stored.samples[i].t * SECOND) < 1, 'on the mission clock');
  });

  // Down to the air at full warp, then the entry at a warp the page can watch.
  assert.equal((await admin.request({ type: 'warp', factor: 100000 })).type, 'ok');
  await admin.waitFor((m) => m.type === 'state' && vesselState(m, LANDER)?.alt_m < ENTRY_WARP_BELOW_M, 120 * SECOND, 'the lander below 160 km');
  assert.equal((await admin.request({ type: 'warp', factor: ENTRY_WARP })).type, 'ok');
  const realtime = (page) => page.evaluate((lander) => globalThis.drm1.stats.realtimeOf(lander, 'alt_m'), LANDER);
  await plot.waitForFunction((lander) => globalThis.drm1.stats.realtimeOf(lander, 'alt_m')?.last.value < 70e3, LANDER, { timeout: 90 * SECOND });
  await plot.screenshot({ path: join(SHOTS, 'mission-control-entry-plot.png') });
  await pilot.waitForFunction(() => Number(document.querySelector('.drm1-vessel[data-vessel="cargo_lander1"]')?.dataset.lat) > -90 &&
    globalThis.drm1.mission.record('cargo_lander1')?.extras?.chutes_deployed === true, null, { timeout: 90 * SECOND });
  await pilot.screenshot({ path: join(SHOTS, 'mission-control-map-descent.png') });
  const touchdown = await landing;
  assert.equal(touchdown.event, 'touchdown');

  // The plot's subscription saw the fall through the entry, in real time.
  await plot.waitForFunction((lander) => globalThis.drm1.mission.record(lander)?.status === 'landed', LANDER);
  const fall = await realtime(plot);
  assert.ok(fall.first.value > 150e3, `the plot began in orbit: ${fall.first.value}`);
  assert.ok(fall.min < 0, `and fell to the ground (below the reference sphere at Isidis): ${fall.min}`);
  assert.ok(fall.count >= 100, `in many real-time points: ${fall.count}`);
  assert.ok(fall.last.utc > fall.first.utc);
  await plot.screenshot({ path: join(SHOTS, 'mission-control-landed-plot.png') });

  // The map: the track ends at the base, where the lander stands.
  const landed = pilot.locator(`.drm1-map-zoom .drm1-vessel[data-vessel="${LANDER}"][data-status="landed"]`);
  await landed.waitFor();
  const place = async (locator) => ({ lat: Number(await locator.getAttribute('data-lat')), lon: Number(await locator.getAttribute('data-lon')) });
  const lander = await place(landed);
  const base = await place(pilot.locator(`.drm1-map-zoom .drm1-base[data-name="${BASE}"]`));
  const trackEnd = await pilot.locator(`.drm1-map-zoom .drm1-track[data-vessel="${LANDER}"] polyline`).last().evaluate((el) => {
    const [lon, lat] = el.getAttribute('points').trim().split(' ').at(-1).split(',').map(Number);
    return { lat: -lat, lon };
  });
  const points = Number(await pilot.locator(`.drm1-map-zoom .drm1-track[data-vessel="${LANDER}"]`).getAttribute('data-points'));
  assert.ok(points > 100, `the track has the flight's points: ${points}`);
  assert.ok(groundDistanceM(lander.lat, lander.lon, base.lat, base.lon) < 2000, 'the lander stands on the base');
  assert.ok(groundDistanceM(trackEnd.lat, trackEnd.lon, base.lat, base.lon) < 2000, `the track ends at the base: ${JSON.stringify(trackEnd)}`);
  await pilot.screenshot({ path: join(SHOTS, 'mission-control-map-landed.png') });

  // The event log (stored, then streamed), the HUD after the landing, and a picture.
  await browse(pilot, `vessel~${LANDER}`, `events~${LANDER}`);
  for (const event of ['deorbit_burn_start', 'entry_interface', 'parachutes_deploy', 'touchdown']) {
    await pilot.locator(`.drm1-event[data-event="${event}"]`).first().waitFor();
  }
  await browse(pilot, `vessel~${LANDER}`, `hud~${LANDER}`);
  await pilot.waitForFunction((tick) => Number(document.querySelector('.drm1-hud .drm1-stamp')?.dataset.tick) > tick &&
    document.querySelectorAll('.drm1-hud-panel').length > 0, touchdown.tick);
  await browse(pilot, `vessel~${LANDER}`, `picture~${LANDER}`);
  await pilot.waitForFunction(() => document.querySelector('.drm1-picture-img')?.naturalWidth === 640, null, { timeout: 60 * SECOND });

  assert.deepEqual(pageErrors, [], 'no errors in the pages');
});
