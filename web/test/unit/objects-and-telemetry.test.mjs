// The object tree and the telemetry provider over a mission model with a record as the server
// sends it, and the HTTP history faked at the fetch.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { telemetryFields, fieldValue, describeExtra } from '../../src/record.js';
import { domainObjectFor, childKeysOf } from '../../src/objects.js';
import { Drm1TelemetryProvider } from '../../src/telemetry.js';
import { MissionModel } from '../../src/mission.js';
import { mjdToUtcMs, historySecondsToUtcMs } from '../../src/time.js';
import { parseKey, makeKey } from '../../src/ids.js';

const LANDER = {
  name: 'cargo_lander1', class: 'DRM1_cargo', status: 'orbiting', alt_m: 200000, agl_m: 198857,
  v_vertical_mps: -0.01, v_horizontal_mps: 3213, lat_deg: -10.66, lon_deg: 74.37, mass_kg: 94010,
  propellant_kg: 48090, peak_g: 0, owner: null, target: { name: 'base', lat_deg: 2.59, lon_deg: 85.891 },
  extras: { aeroshell: 'attached', com_offset_m: -0.2, wind_profile_samples: 0, legs_deployed: false }
};

function missionWith(records, { history = [], epoch = 54613.125 } = {}) {
  const asked = [];
  const fetchImpl = async (url) => {
    asked.push(new URL(url, 'http://x'));
    return { ok: true, status: 200, headers: new Map([['X-DRM1-Epoch-MJD', String(epoch)]]), json: async () => history };
  };
  const m = new MissionModel({ on() {} }, { fetchImpl });
  m.vessels = records.map((r) => ({ name: r.name, attached_to: null }));
  m.bases = [{ name: 'Isidis Highlands DRM1 base', lat_deg: 2.59, lon_deg: 85.891, radius_m: 2000 }];
  m.epochMjd = epoch;
  m.receiveState({ mjd: epoch + 0.01, t: 864, vessels: records });
  return { mission: m, asked };
}

test("a record's telemetry is its numeric fields and its class's numeric extras", () => {
  const fields = telemetryFields(LANDER).map((f) => f.field);
  assert.deepEqual(fields.slice(0, 9), ['alt_m', 'agl_m', 'v_vertical_mps', 'v_horizontal_mps', 'lat_deg', 'lon_deg', 'mass_kg', 'propellant_kg', 'peak_g']);
  assert.deepEqual(fields.slice(9), ['extras.com_offset_m', 'extras.wind_profile_samples']);
  assert.equal(fieldValue(LANDER, 'extras.com_offset_m'), -0.2);
  assert.equal(fieldValue(LANDER, 'alt_m'), 200000);
  assert.deepEqual(describeExtra('density_kgm3'), { name: 'density', unit: 'kg/m³' });
  assert.deepEqual(describeExtra('wind_east_mps'), { name: 'wind east', unit: 'm/s' });
  assert.deepEqual(describeExtra('alive'), { name: 'alive', unit: '' });
});

test('the tree: mission, map, bases, vessels, and under a vessel its views and points', () => {
  const { mission } = missionWith([LANDER]);
  assert.deepEqual(childKeysOf('mission', mission), ['map', 'bases', 'vessel~cargo_lander1']);
  assert.deepEqual(childKeysOf('bases', mission), ['base~0']);
  assert.equal(domainObjectFor('base~0', mission).name, 'Isidis Highlands DRM1 base');
  const children = childKeysOf('vessel~cargo_lander1', mission);
  assert.deepEqual(children.slice(0, 4), ['events~cargo_lander1', 'hud~cargo_lander1', 'picture~cargo_lander1', 'keys~cargo_lander1']);
  assert.ok(children.includes('tlm~cargo_lander1~extras.com_offset_m'));
  for (const key of children) assert.ok(domainObjectFor(key, mission), key);
  const alt = domainObjectFor('tlm~cargo_lander1~alt_m', mission);
  assert.equal(alt.type, 'drm1.telemetry');
  assert.deepEqual(alt.telemetry.values.map((v) => v.hints), [{ domain: 1 }, { range: 1 }]);
  assert.equal(alt.telemetry.values[1].unit, 'm');
  assert.equal(domainObjectFor('vessel~ghost', mission), undefined);
  assert.equal(domainObjectFor('tlm~cargo_lander1~soul', mission), undefined);
  assert.deepEqual(parseKey(makeKey('tlm', 'a.b', 'extras.x_m')), { kind: 'tlm', vessel: 'a.b', field: 'extras.x_m' });
});

test('a historical request asks /history in history seconds and answers on the UTC axis', async () => {
  const epoch = 54613.125;
  const history = [{ t: 0, value: 200000 }, { t: 1, value: 199999.9 }, { t: 2, value: 199999.8 }];
  const { mission, asked } = missionWith([LANDER], { history, epoch });
  const provider = new Drm1TelemetryProvider(mission);
  const alt = domainObjectFor('tlm~cargo_lander1~alt_m', mission);
  assert.ok(provider.supportsRequest(alt) && provider.supportsSubscribe(alt));
  const data = await provider.request(alt, { start: mjdToUtcMs(epoch) - 60000, end: historySecondsToUtcMs(120, epoch) });
  const q = asked[0].searchParams;
  assert.equal(asked[0].pathname, '/history');
  assert.deepEqual([q.get('vessel'), q.get('field'), Number(q.get('start')), Math.round(Number(q.get('end')))], ['cargo_lander1', 'alt_m', 0, 120]);
  assert.deepEqual(data.map((d) => d.value), history.map((s) => s.value));
  assert.equal(data[1].utc - data[0].utc, 1000);
  assert.deepEqual(await provider.request(alt, { start: 1, end: 0 }), [], 'an empty range asks nothing');
  const latest = await provider.request(alt, { start: mjdToUtcMs(epoch), end: historySecondsToUtcMs(5, epoch), strategy: 'latest', size: 1 });
  assert.deepEqual(latest.map((d) => d.value), [199999.8]);
});

test('real time: each state gives a subscriber its field at the mission time, until it unsubscribes', () => {
  const { mission } = missionWith([LANDER]);
  const provider = new Drm1TelemetryProvider(mission);
  const got = [];
  const off = provider.subscribe(domainObjectFor('tlm~cargo_lander1~extras.com_offset_m', mission), (d) => got.push(d));
  mission.receiveState({ mjd: 54613.2, vessels: [{ ...LANDER, extras: { com_offset_m: 0.3 } }] });
  mission.receiveState({ mjd: 54613.3, vessels: [{ name: 'other', alt_m: 1 }] });
  off();
  mission.receiveState({ mjd: 54613.4, vessels: [LANDER] });
  assert.deepEqual(got, [{ utc: mjdToUtcMs(54613.2), value: 0.3 }]);
  assert.equal(provider.stats.realtimeOf('cargo_lander1', 'extras.com_offset_m').count, 1);
});
