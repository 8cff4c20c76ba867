// The DRM1 plugin for Open MCT: one `/ws` session with the mission server, the object tree, the
// telemetry provider, the mission clock, and the views Open MCT lacks (map, HUD, picture, event
// log, key panel). `connectMission` comes first (the tree and the clock need the mission), then
// `openmct.install(Drm1Plugin(mission))`.

import { Drm1Connection, defaultWebSocketUrl } from './connection.js';
import { MissionModel } from './mission.js';
import { MissionClock } from './clock.js';
import { installObjects } from './objects.js';
import { Drm1TelemetryProvider, TelemetryStats } from './telemetry.js';
import { mapView } from './views/map.js';
import { hudView } from './views/hud.js';
import { pictureView } from './views/picture.js';
import { eventLogView } from './views/events.js';
import { keyPanelView } from './views/keys.js';
import { askForCredentials } from './views/login.js';

/// `askCredentials`: how a server with users gets a name and token (the page's form by default).
export async function connectMission({ url = defaultWebSocketUrl(), name, askCredentials = askForCredentials } = {}) {
  const pilot = name ?? `mission-control-${Math.random().toString(36).slice(2, 8)}`;
  const mission = new MissionModel(new Drm1Connection(url, { name: pilot }));
  return mission.start({ askCredentials });
}

export default function Drm1Plugin(mission) {
  return function install(openmct) {
    const stats = new TelemetryStats();
    openmct.time.addClock(new MissionClock(mission));
    installObjects(openmct, mission);
    openmct.telemetry.addProvider(new Drm1TelemetryProvider(mission, stats));
    for (const view of [mapView, hudView, pictureView, eventLogView, keyPanelView]) {
      openmct.objectViews.addProvider(view(openmct, mission));
    }
    // What the page's own tests read (the browser test, and anyone at the console).
    globalThis.drm1 = { mission, stats };
  };
}
