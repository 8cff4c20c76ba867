// Ground tracks on an equirectangular map of Mars: longitude east +, latitude north +, both in
// degrees, drawn as SVG user units (x = lon, y = -lat).

/// Orbiter's reference sphere for Mars (the `alt_m` sphere), in metres.
export const MARS_RADIUS_M = 3390e3;

export function wrapLongitude(lon) {
  return ((((lon + 180) % 360) + 360) % 360) - 180;
}

/// Great-circle distance on the reference sphere (haversine), in metres.
export function groundDistanceM(lat1, lon1, lat2, lon2) {
  const rad = Math.PI / 180;
  const dLat = (lat2 - lat1) * rad;
  const dLon = (lon2 - lon1) * rad;
  const a =
    Math.sin(dLat / 2) ** 2 + Math.cos(lat1 * rad) * Math.cos(lat2 * rad) * Math.sin(dLon / 2) ** 2;
  return 2 * MARS_RADIUS_M * Math.asin(Math.min(1, Math.sqrt(a)));
}

/// A track [{lat, lon}] cut where it crosses the 180th meridian, so that no segment spans the map.
export function splitAtAntimeridian(points) {
  const segments = [];
  let current = [];
  let previous = null;
  for (const p of points) {
    const lon = wrapLongitude(p.lon);
    if (previous !== null && Math.abs(lon - previous) > 180) {
      if (current.length) segments.push(current);
      current = [];
    }
    current.push({ lat: p.lat, lon });
    previous = lon;
  }
  if (current.length) segments.push(current);
  return segments;
}

/// SVG `points` of a segment.
export function svgPoints(segment) {
  return segment.map((p) => `${p.lon.toFixed(5)},${(-p.lat).toFixed(5)}`).join(' ');
}

/// A square window `halfWidthDeg` either side of a place, as an SVG viewBox.
export function viewBoxAround(lat, lon, halfWidthDeg) {
  const w = 2 * halfWidthDeg;
  return `${(lon - halfWidthDeg).toFixed(5)} ${(-lat - halfWidthDeg).toFixed(5)} ${w} ${w}`;
}

/// Metres on the ground as degrees of latitude (for circles of a base's radius).
export function metresToDegrees(m) {
  return (m / MARS_RADIUS_M) * (180 / Math.PI);
}
