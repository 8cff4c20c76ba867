// The mission-control application: Open MCT (its prebuilt bundle, loaded by index.html as the
// global `openmct`) with the DRM1 plugin, its conductor on the mission clock.

import Drm1Plugin, { connectMission } from './plugin.js';
import { MISSION_CLOCK_KEY } from './clock.js';

const WINDOW_BEHIND_MS = 30 * 60 * 1000;  // 30 mission minutes: a whole entry at a glance
const WINDOW_AHEAD_MS = 60 * 1000;

const openmct = globalThis.openmct;
const status = document.getElementById('drm1-status');

try {
  const mission = await connectMission();
  status?.remove();
  openmct.setAssetPath('openmct');
  openmct.install(openmct.plugins.LocalStorage());
  openmct.install(openmct.plugins.MyItems());
  openmct.install(openmct.plugins.Espresso());
  openmct.install(openmct.plugins.UTCTimeSystem());
  openmct.install(Drm1Plugin(mission));
  const now = mission.nowUtcMs();
  openmct.install(
    openmct.plugins.Conductor({
      menuOptions: [
        {
          name: 'Mission clock',
          timeSystem: 'utc',
          clock: MISSION_CLOCK_KEY,
          clockOffsets: { start: -WINDOW_BEHIND_MS, end: WINDOW_AHEAD_MS }
        },
        { name: 'Fixed', timeSystem: 'utc', bounds: { start: now - WINDOW_BEHIND_MS, end: now } }
      ]
    })
  );
  openmct.start();
} catch (e) {
  if (status) status.textContent = `Cannot reach the mission server: ${e.message}`;
  throw e;
}
