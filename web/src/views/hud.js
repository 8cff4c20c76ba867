// The vessel's HUD pages as they update (the `hud` message, asked again each second).

import { TYPES } from '../ids.js';
import { h, repeat, viewProvider } from './dom.js';

const HUD_PERIOD_MS = 1000;

export function renderPanel(panel) {
  return h('section', { class: 'drm1-hud-panel', 'data-page': panel.page },
    h('h3', {}, panel.title),
    h('div', { class: 'drm1-hud-lines' }, (panel.header ?? []).map((line) => h('div', {}, line))),
    h('table', { class: 'drm1-hud-rows' },
      (panel.rows ?? []).map((row) => [
        h('tr', { class: 'drm1-hud-labels' }, row.map((cell) => h('th', {}, cell.label))),
        h('tr', { class: 'drm1-hud-values' }, row.map((cell) => h('td', { 'data-key': cell.key }, cell.text)))
      ])),
    h('div', { class: 'drm1-hud-lines' }, (panel.footer ?? []).map((line) => h('div', {}, line))));
}

export function hudView(openmct, mission) {
  return viewProvider(openmct, {
    key: 'drm1.hud',
    name: 'HUD',
    cssClass: 'icon-tabular-realtime',
    types: [TYPES.hud, TYPES.vessel],
    create(domainObject, element) {
      const vessel = domainObject.drm1.vessel;
      const stamp = h('div', { class: 'drm1-stamp' });
      const pages = h('div', { class: 'drm1-hud-pages' });
      element.append(h('div', { class: 'drm1-panel drm1-hud', 'data-vessel': vessel }, stamp, pages));
      return repeat(async () => {
        const hud = await mission.connection.request({ type: 'hud', vessel });
        if (hud.type !== 'ok') {
          stamp.textContent = `${hud.code}: ${hud.message}`;
          return;
        }
        stamp.textContent = `tick ${hud.tick}, mission time ${hud.t.toFixed(1)} s`;
        stamp.dataset.tick = hud.tick;
        pages.replaceChildren(...hud.panels.map(renderPanel));
      }, HUD_PERIOD_MS);
    }
  });
}
