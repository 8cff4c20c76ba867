// The event log: a vessel's stored events (`GET /history` with field `events`) and then each
// `event` the server streams for it, newest first.

import { TYPES } from '../ids.js';
import { h, formatNumber, viewProvider } from './dom.js';

export function eventRow(event) {
  return h('tr', { class: 'drm1-event', 'data-event': event.event },
    h('td', {}, formatNumber(event.t, 1)),
    h('td', {}, event.event),
    h('td', {}, event.other ?? event.crew ?? event.owner ?? ''),
    h('td', {}, formatNumber(event.alt_m, 0)),
    h('td', {}, formatNumber(event.speed_mps, 1)));
}

export function eventLogView(openmct, mission) {
  return viewProvider(openmct, {
    key: 'drm1.events',
    name: 'Event log',
    cssClass: 'icon-list-view',
    types: [TYPES.events, TYPES.vessel],
    create(domainObject, element) {
      const vessel = domainObject.drm1.vessel;
      const body = h('tbody');
      element.append(h('div', { class: 'drm1-panel drm1-events', 'data-vessel': vessel },
        h('table', { class: 'drm1-event-table' },
          h('thead', {}, h('tr', {}, ['mission t (s)', 'event', 'with', 'alt (m)', 'speed (m/s)'].map((t) => h('th', {}, t)))),
          body)));
      const seen = new Set();
      const add = (event) => {
        const id = `${event.tick}/${event.event}/${event.other ?? ''}`;
        if (seen.has(id)) return;
        seen.add(id);
        body.prepend(eventRow(event));
      };
      const off = mission.connection.on('event', (e) => {
        if (e.vessel === vessel) add(e);
      });
      mission.history(vessel, 'events', 0, 1e9).then((samples) => samples.forEach((s) => add(s.value)));
      return off;
    }
  });
}
