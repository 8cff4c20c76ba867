// What the views compute from the server's replies, without a page: the map's predicted chute
// point from a HUD reply and its tracks from two history series, and the key panel's labels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { predictedChutePoint, joinTrack } from '../../src/views/map.js';
import { keyLabel } from '../../src/views/keys.js';

test("the predicted chute point is the entry predictor's, wherever its page is", () => {
  const hud = {
    panels: [
      { page: 'cargo', rows: [[{ key: 'carried_kg', value: 0 }]] },
      { page: 'entry', rows: [[{ key: 'glide_km', value: 3126 }, { key: 'chute_lon_deg', value: 86.1 }], [{ key: 'chute_lat_deg', value: 2.7 }]] }
    ]
  };
  assert.deepEqual(predictedChutePoint(hud), { lat: 2.7, lon: 86.1 });
  assert.equal(predictedChutePoint({ panels: [{ rows: [[{ key: 'chute_lon_deg', value: 1 }]] }] }), null, 'half a place is none');
  assert.equal(predictedChutePoint({}), null);
});

test('a track joins latitude and longitude samples of the same second only', () => {
  const lats = [{ t: 0, value: 1 }, { t: 1, value: 2 }, { t: 2, value: 3 }];
  const lons = [{ t: 0, value: 10 }, { t: 2, value: 30 }];
  assert.deepEqual(joinTrack(lats, lons), [{ t: 0, lat: 1, lon: 10 }, { t: 2, lat: 3, lon: 30 }]);
});

test('key labels as key_applied names them', () => {
  assert.equal(keyLabel({ key: 'q', shift: false, ctrl: false }), 'q');
  assert.equal(keyLabel({ key: 'k', shift: true, ctrl: false }), 'shift+k');
  assert.equal(keyLabel({ key: 'd', shift: false, ctrl: true }), 'ctrl+d');
});
