// Mission time on Open MCT's UTC axis, and ground tracks on the map.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mjdToUtcMs, utcMsToMjd, historySecondsToUtcMs, utcMsToHistorySeconds } from '../../src/time.js';
import { groundDistanceM, splitAtAntimeridian, wrapLongitude, svgPoints, metresToDegrees, MARS_RADIUS_M } from '../../src/geo.js';

test('MJD and UTC milliseconds agree with the calendar and round-trip', () => {
  assert.equal(mjdToUtcMs(40587), 0);
  assert.equal(new Date(mjdToUtcMs(54613.125)).toISOString(), '2008-05-27T03:00:00.000Z');
  for (const mjd of [51544.5, 54613.12501, 60000.999]) assert.ok(Math.abs(utcMsToMjd(mjdToUtcMs(mjd)) - mjd) < 1e-9);
});

test('history seconds count from the epoch and round-trip through UTC', () => {
  const epoch = 54613.125;
  assert.equal(historySecondsToUtcMs(0, epoch), mjdToUtcMs(epoch));
  assert.equal(historySecondsToUtcMs(90, epoch) - historySecondsToUtcMs(0, epoch), 90000);
  for (const t of [0, 1.5, 7476.2]) assert.ok(Math.abs(utcMsToHistorySeconds(historySecondsToUtcMs(t, epoch), epoch) - t) < 1e-3);
});

test('distances on the reference sphere', () => {
  assert.equal(groundDistanceM(2.59, 85.891, 2.59, 85.891), 0);
  const quarter = groundDistanceM(0, 0, 0, 90);
  assert.ok(Math.abs(quarter - (Math.PI / 2) * MARS_RADIUS_M) < 1e-6);
  assert.ok(Math.abs(groundDistanceM(0, 179.5, 0, -179.5) - groundDistanceM(0, 0, 0, 1)) < 1e-6, 'across the antimeridian');
  assert.ok(Math.abs(metresToDegrees(groundDistanceM(0, 0, 1, 0)) - 1) < 1e-9);
});

test('a track is cut where it crosses the 180th meridian, and nowhere else', () => {
  assert.equal(wrapLongitude(190), -170);
  assert.equal(wrapLongitude(-190), 170);
  const track = [170, 175, 179, -179, -175, -170].map((lon, i) => ({ lat: i, lon }));
  const segments = splitAtAntimeridian(track);
  assert.deepEqual(segments.map((s) => s.length), [3, 3]);
  assert.deepEqual(splitAtAntimeridian([{ lat: 0, lon: 10 }, { lat: 1, lon: 20 }]).length, 1);
  assert.equal(svgPoints([{ lat: 2.5, lon: 85 }]), '85.00000,-2.50000');
});
