// The object tree: the mission; under it the map, the bases and each vessel; under a vessel its
// telemetry points (telemetryFields of its record), its events, its HUD, its picture and its
// key panel. Objects are made from what the mission model knows when Open MCT asks.

import { NAMESPACE, MISSION_KEY, MAP_KEY, BASES_KEY, TYPES, makeKey, parseKey, identifier } from './ids.js';
import { telemetryFields } from './record.js';

export const TYPE_DEFINITIONS = {
  [TYPES.mission]: { name: 'DRM1 mission', cssClass: 'icon-folder', description: 'A mission of the DRM1 server' },
  [TYPES.bases]: { name: 'DRM1 bases', cssClass: 'icon-folder', description: "The mission's bases" },
  [TYPES.base]: { name: 'DRM1 base', cssClass: 'icon-target', description: 'A base on Mars' },
  [TYPES.map]: { name: 'DRM1 map of Mars', cssClass: 'icon-image', description: 'Ground tracks, bases and landing points' },
  [TYPES.vessel]: { name: 'DRM1 vessel', cssClass: 'icon-object', description: 'A vessel and its telemetry' },
  [TYPES.telemetry]: { name: 'DRM1 telemetry point', cssClass: 'icon-telemetry', description: 'A numeric field of a vessel record' },
  [TYPES.events]: { name: 'DRM1 event log', cssClass: 'icon-list-view', description: "A vessel's events" },
  [TYPES.hud]: { name: 'DRM1 HUD', cssClass: 'icon-tabular-realtime', description: "A vessel's HUD pages" },
  [TYPES.picture]: { name: 'DRM1 picture', cssClass: 'icon-camera', description: "The renderer's latest picture of a vessel" },
  [TYPES.keys]: { name: 'DRM1 key panel', cssClass: 'icon-command', description: "A vessel's keys, for its pilot" }
};

function object(key, type, name, location, extra = {}) {
  return { identifier: identifier(key), type, name, location: location ? `${NAMESPACE}:${location}` : 'ROOT', ...extra };
}

function telemetryObject(vessel, point) {
  const key = makeKey('tlm', vessel, point.field);
  return object(key, TYPES.telemetry, `${vessel} ${point.name}`, makeKey('vessel', vessel), {
    telemetry: {
      values: [
        { key: 'utc', source: 'utc', name: 'Mission time', format: 'utc', hints: { domain: 1 } },
        {
          key: 'value',
          name: point.name,
          unit: point.unit,
          format: 'float',
          hints: { range: 1 }
        }
      ]
    },
    drm1: { vessel, field: point.field }
  });
}

/// The domain object a key names, from the mission model; undefined when it names nothing.
export function domainObjectFor(key, mission) {
  if (key === MISSION_KEY) {
    return object(MISSION_KEY, TYPES.mission, `DRM1 mission ${mission.name}`, null, { composition: [] });
  }
  if (key === MAP_KEY) return object(MAP_KEY, TYPES.map, 'Map of Mars', MISSION_KEY);
  if (key === BASES_KEY) return object(BASES_KEY, TYPES.bases, 'Bases', MISSION_KEY, { composition: [] });
  const { kind, vessel, field, index } = parseKey(key);
  if (kind === 'base') {
    const base = mission.bases[index];
    return base && object(key, TYPES.base, base.name, BASES_KEY, { drm1: { base } });
  }
  if (!mission.vessel(vessel) && !mission.record(vessel)) return undefined;
  const location = makeKey('vessel', vessel);
  const drm1 = { vessel };
  switch (kind) {
    case 'vessel':
      return object(key, TYPES.vessel, vessel, MISSION_KEY, { composition: [], drm1 });
    case 'tlm': {
      const point = telemetryFields(mission.record(vessel) ?? {}).find((p) => p.field === field);
      return point && telemetryObject(vessel, point);
    }
    case 'events':
      return object(key, TYPES.events, `${vessel} events`, location, { drm1 });
    case 'hud':
      return object(key, TYPES.hud, `${vessel} HUD`, location, { drm1 });
    case 'picture':
      return object(key, TYPES.picture, `${vessel} picture`, location, { drm1 });
    case 'keys':
      return object(key, TYPES.keys, `${vessel} keys`, location, { drm1 });
    default:
      return undefined;
  }
}

/// The keys of an object's children.
export function childKeysOf(key, mission) {
  if (key === MISSION_KEY) {
    return [MAP_KEY, BASES_KEY, ...mission.vessels.map((v) => makeKey('vessel', v.name))];
  }
  if (key === BASES_KEY) return mission.bases.map((_, i) => makeKey('base', i));
  const { kind, vessel } = parseKey(key);
  if (kind !== 'vessel') return [];
  const points = telemetryFields(mission.record(vessel) ?? {}).map((p) => makeKey('tlm', vessel, p.field));
  return [...['events', 'hud', 'picture', 'keys'].map((k) => makeKey(k, vessel)), ...points];
}

export function installObjects(openmct, mission) {
  for (const [type, definition] of Object.entries(TYPE_DEFINITIONS)) {
    openmct.types.addType(type, { ...definition, creatable: false });
  }
  openmct.objects.addRoot(identifier(MISSION_KEY));
  openmct.objects.addProvider(NAMESPACE, {
    get(id) {
      const o = domainObjectFor(id.key, mission);
      return o ? Promise.resolve(o) : Promise.reject(new Error(`no DRM1 object ${id.key}`));
    }
  });
  openmct.composition.addProvider({
    appliesTo(domainObject) {
      return domainObject.identifier.namespace === NAMESPACE && Array.isArray(domainObject.composition);
    },
    load(domainObject) {
      return Promise.resolve(childKeysOf(domainObject.identifier.key, mission).map(identifier));
    }
  });
}
