// A map of Mars (equirectangular, east +): each vessel's ground track (its history, then the
// state stream), the bases with their 2 km grounds, a lander's target from its record and the
// chute point its entry predictor gives on the HUD. Beside the whole planet, a window 4 degrees
// either side of the followed vessel's target (or of the vessel) shows the end of the landing.
// The SVG elements carry their places as data attributes (data-lat, data-lon).

import { TYPES } from '../ids.js';
import { metresToDegrees, splitAtAntimeridian, svgPoints, viewBoxAround, wrapLongitude } from '../geo.js';
import { h, repeat, viewProvider } from './dom.js';

const ZOOM_HALF_WIDTH_DEG = 4;
const MAX_TRACK_POINTS = 20000;
const PREDICTION_PERIOD_MS = 2000;
const COLOURS = ['#ffcc33', '#33ccff', '#ff6699', '#99ff66', '#cc99ff', '#ff9933'];

/// The places a HUD reply predicts for a lander: its entry predictor's chute point.
export function predictedChutePoint(hud) {
  for (const panel of hud.panels ?? []) {
    const cells = new Map(panel.rows.flat().map((c) => [c.key, c.value]));
    if (cells.has('chute_lat_deg') && cells.has('chute_lon_deg')) {
      return { lat: cells.get('chute_lat_deg'), lon: cells.get('chute_lon_deg') };
    }
  }
  return null;
}

/// Joins two history series ([{t, value}]) on their times into [{t, lat, lon}].
export function joinTrack(lats, lons) {
  const lonAt = new Map(lons.map((s) => [s.t, s.value]));
  return lats.filter((s) => lonAt.has(s.t)).map((s) => ({ t: s.t, lat: s.value, lon: lonAt.get(s.t) }));
}

function graticule(stepDeg) {
  const lines = [];
  for (let lon = -180; lon <= 180; lon += stepDeg) lines.push(h('line', { x1: lon, y1: -90, x2: lon, y2: 90 }));
  for (let lat = -90; lat <= 90; lat += stepDeg) lines.push(h('line', { x1: -180, y1: -lat, x2: 180, y2: -lat }));
  return h('g', { class: 'drm1-graticule' }, lines);
}

export function mapView(openmct, mission) {
  return viewProvider(openmct, {
    key: 'drm1.map',
    name: 'Map of Mars',
    cssClass: 'icon-image',
    types: [TYPES.map, TYPES.vessel],
    create(domainObject, element) {
      const followed = () =>
        domainObject.drm1?.vessel ??
        mission.vessels.find((v) => !v.attached_to && mission.record(v.name)?.target)?.name ??
        mission.vessels[0]?.name;
      const tracks = new Map();  // vessel -> [{lat, lon}]
      let prediction = null;
      const whole = h('svg', { class: 'drm1-map-whole', viewBox: '-180 -90 360 180', preserveAspectRatio: 'xMidYMid meet' });
      const zoom = h('svg', { class: 'drm1-map-zoom', preserveAspectRatio: 'xMidYMid meet' });
      const legend = h('div', { class: 'drm1-map-legend' });
      element.append(h('div', { class: 'drm1-panel drm1-map', 'data-followed': followed() ?? '' },
        h('div', { class: 'drm1-map-row' },
          h('figure', {}, whole, h('figcaption', {}, 'Mars, 30 degree grid')),
          h('figure', {}, zoom, h('figcaption', { class: 'drm1-zoom-caption' }))),
        legend));

      const shownVessels = () => mission.vessels.filter((v) => !v.attached_to && v.name);
      const draw = () => {
        const focus = followed();
        const focusRecord = mission.record(focus);
        const centre = focusRecord?.target
          ? { lat: focusRecord.target.lat_deg, lon: focusRecord.target.lon_deg }
          : focusRecord && { lat: focusRecord.lat_deg, lon: focusRecord.lon_deg };
        const scale = ZOOM_HALF_WIDTH_DEG / 60;  // marker sizes in the zoomed window
        for (const [svg, s] of [[whole, 1], [zoom, scale]]) {
          const layers = [graticule(svg === whole ? 30 : 1)];
          mission.bases.forEach((b) => {
            layers.push(h('g', { class: 'drm1-base', 'data-name': b.name, 'data-lat': b.lat_deg, 'data-lon': b.lon_deg },
              h('circle', { cx: b.lon_deg, cy: -b.lat_deg, r: Math.max(metresToDegrees(b.radius_m), 1.2 * s), class: 'drm1-base-ground' }),
              h('rect', { x: b.lon_deg - 0.8 * s, y: -b.lat_deg - 0.8 * s, width: 1.6 * s, height: 1.6 * s, class: 'drm1-base-mark' }),
              h('text', { x: b.lon_deg + 1.5 * s, y: -b.lat_deg - 1.5 * s, 'font-size': 4 * s }, b.name)));
          });
          shownVessels().forEach((v, i) => {
            const colour = COLOURS[i % COLOURS.length];
            const track = tracks.get(v.name) ?? [];
            const record = mission.record(v.name);
            const group = h('g', { class: 'drm1-track', 'data-vessel': v.name, 'data-points': track.length, stroke: colour });
            for (const segment of splitAtAntimeridian(track)) {
              group.append(h('polyline', { points: svgPoints(segment), fill: 'none' }));
            }
            layers.push(group);
            if (record?.target?.lat_deg !== undefined) {
              const t = record.target;
              layers.push(h('g', { class: 'drm1-target', 'data-vessel': v.name, 'data-lat': t.lat_deg, 'data-lon': t.lon_deg, stroke: colour },
                h('line', { x1: t.lon_deg - s, y1: -t.lat_deg - s, x2: t.lon_deg + s, y2: -t.lat_deg + s }),
                h('line', { x1: t.lon_deg - s, y1: -t.lat_deg + s, x2: t.lon_deg + s, y2: -t.lat_deg - s })));
            }
            if (record) {
              const lon = wrapLongitude(record.lon_deg);
              layers.push(h('circle', {
                class: 'drm1-vessel', 'data-vessel': v.name, 'data-status': record.status,
                'data-lat': record.lat_deg, 'data-lon': record.lon_deg, cx: lon, cy: -record.lat_deg, r: 1.2 * s, fill: colour
              }, h('title', {}, `${v.name} (${record.status})`)));
            }
          });
          if (prediction && prediction.vessel === focus) {
            layers.push(h('circle', {
              class: 'drm1-prediction', 'data-vessel': focus, 'data-lat': prediction.lat, 'data-lon': prediction.lon,
              cx: prediction.lon, cy: -prediction.lat, r: 1.5 * s, fill: 'none'
            }, h('title', {}, 'predicted chute point (entry predictor)')));
          }
          svg.replaceChildren(...layers);
        }
        if (centre) zoom.setAttribute('viewBox', viewBoxAround(centre.lat, centre.lon, ZOOM_HALF_WIDTH_DEG));
        element.querySelector('.drm1-zoom-caption').textContent = focus
          ? `${focus}: ${ZOOM_HALF_WIDTH_DEG} degrees either side of its ${focusRecord?.target ? 'target' : 'place'}, 1 degree grid`
          : '';
        legend.replaceChildren(...shownVessels().map((v, i) =>
          h('span', { style: `color: ${COLOURS[i % COLOURS.length]}` }, `● ${v.name} `)),
          h('span', {}, '  ■ base   × target   ○ predicted chute point'));
      };

      let lastT = new Map();
      const offState = mission.onState((state) => {
        for (const r of state.vessels ?? []) {
          if (typeof r.lat_deg !== 'number' || lastT.get(r.name) === state.t) continue;
          lastT.set(r.name, state.t);
          const track = tracks.get(r.name) ?? [];
          track.push({ lat: r.lat_deg, lon: r.lon_deg });
          if (track.length > MAX_TRACK_POINTS) track.splice(0, track.length - MAX_TRACK_POINTS);
          tracks.set(r.name, track);
        }
        draw();
      });
      // The tracks so far, from the history; what streamed meanwhile follows them.
      for (const v of shownVessels()) {
        Promise.all([mission.history(v.name, 'lat_deg', 0, 1e9), mission.history(v.name, 'lon_deg', 0, 1e9)]).then(([lats, lons]) => {
          tracks.set(v.name, [...joinTrack(lats, lons), ...(tracks.get(v.name) ?? [])]);
          draw();
        });
      }
      const stopPrediction = repeat(async () => {
        const focus = followed();
        const record = mission.record(focus);
        if (!focus || !record?.target || record.status === 'landed') {
          prediction = null;
          return;
        }
        const hud = await mission.connection.request({ type: 'hud', vessel: focus });
        const p = hud.type === 'ok' ? predictedChutePoint(hud) : null;
        prediction = p && { vessel: focus, ...p };
      }, PREDICTION_PERIOD_MS);
      draw();
      return () => {
        offState();
        stopPrediction();
      };
    }
  });
}
