// The DRM1 plugin's object identifiers: namespace `drm1`, keys `KIND~VESSEL~FIELD` (vessel names
// are [A-Za-z0-9_.-], so `~` never appears in one).

export const NAMESPACE = 'drm1';
export const MISSION_KEY = 'mission';
export const MAP_KEY = 'map';
export const BASES_KEY = 'bases';

export const TYPES = {
  mission: 'drm1.mission',
  bases: 'drm1.bases',
  base: 'drm1.base',
  map: 'drm1.map',
  vessel: 'drm1.vessel',
  telemetry: 'drm1.telemetry',
  events: 'drm1.events',
  hud: 'drm1.hud',
  picture: 'drm1.picture',
  keys: 'drm1.keys'
};

export function makeKey(kind, ...parts) {
  return [kind, ...parts].join('~');
}

/// {kind, vessel, field} of a key; `field` only for telemetry points, `index` for bases.
export function parseKey(key) {
  const [kind, first, ...rest] = key.split('~');
  if (kind === 'base') return { kind, index: Number(first) };
  return { kind, vessel: first, field: rest.length ? rest.join('~') : undefined };
}

export function identifier(key) {
  return { namespace: NAMESPACE, key };
}
