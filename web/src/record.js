// What of a vessel record is telemetry: the record's numeric fields and its class's numeric
// extras (the same set the server's history stores), with names and units for Open MCT.

export const RECORD_FIELDS = [
  { field: 'alt_m', name: 'Altitude', unit: 'm' },
  { field: 'agl_m', name: 'Height above ground', unit: 'm' },
  { field: 'v_vertical_mps', name: 'Vertical speed', unit: 'm/s' },
  { field: 'v_horizontal_mps', name: 'Horizontal speed', unit: 'm/s' },
  { field: 'lat_deg', name: 'Latitude', unit: 'deg' },
  { field: 'lon_deg', name: 'Longitude', unit: 'deg' },
  { field: 'mass_kg', name: 'Mass', unit: 'kg' },
  { field: 'propellant_kg', name: 'Propellant', unit: 'kg' },
  { field: 'peak_g', name: 'Peak load', unit: 'g' }
];

// Longest suffix first: `_kgm3` before `_m3` before `_m`.
const UNIT_SUFFIXES = [
  ['_kgm3', 'kg/m³'],
  ['_kwh', 'kWh'],
  ['_mps', 'm/s'],
  ['_deg', 'deg'],
  ['_min', 'min'],
  ['_m3', 'm³'],
  ['_kg', 'kg'],
  ['_kw', 'kW'],
  ['_km', 'km'],
  ['_pa', 'Pa'],
  ['_m', 'm'],
  ['_s', 's'],
  ['_n', 'N'],
  ['_k', 'K'],
  ['_h', 'h']
];

/// `com_offset_m` -> {name: 'com offset', unit: 'm'}.
export function describeExtra(name) {
  for (const [suffix, unit] of UNIT_SUFFIXES) {
    if (name.endsWith(suffix) && name.length > suffix.length) {
      return { name: name.slice(0, -suffix.length).replaceAll('_', ' '), unit };
    }
  }
  return { name: name.replaceAll('_', ' '), unit: '' };
}

/// The telemetry points of one vessel record: [{field, name, unit}], record fields first.
export function telemetryFields(record) {
  const fields = RECORD_FIELDS.filter((f) => typeof record[f.field] === 'number');
  const extras = Object.entries(record.extras ?? {})
    .filter(([, value]) => typeof value === 'number')
    .map(([name]) => ({ field: `extras.${name}`, ...describeExtra(name) }))
    .sort((a, b) => a.field.localeCompare(b.field));
  return [...fields, ...extras];
}

/// A field's value in a record (`extras.NAME` reads the extras), or undefined.
export function fieldValue(record, field) {
  if (!record) return undefined;
  if (field.startsWith('extras.')) return record.extras?.[field.slice('extras.'.length)];
  return record[field];
}
