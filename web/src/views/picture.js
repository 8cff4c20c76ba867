// The renderer's latest picture of a vessel (`GET /render`), drawn again as soon as the last one
// has arrived and a moment has passed; the camera is the user's choice.

import { TYPES } from '../ids.js';
import { h, repeat, viewProvider } from './dom.js';

const PICTURE_PERIOD_MS = 2000;
export const CAMERAS = ['chase', 'target', 'ground', 'orbit'];

export function pictureView(openmct, mission) {
  return viewProvider(openmct, {
    key: 'drm1.picture',
    name: 'Picture',
    cssClass: 'icon-camera',
    types: [TYPES.picture, TYPES.vessel],
    create(domainObject, element) {
      const vessel = domainObject.drm1.vessel;
      const camera = h('select', { class: 'drm1-camera' }, CAMERAS.map((c) => h('option', { value: c }, c)));
      const stamp = h('span', { class: 'drm1-stamp' });
      const img = h('img', { class: 'drm1-picture-img', alt: `${vessel} from the renderer` });
      element.append(h('div', { class: 'drm1-panel drm1-picture', 'data-vessel': vessel },
        h('div', { class: 'drm1-toolbar' }, 'camera ', camera, stamp), img));
      let url = null;
      const stop = repeat(async () => {
        const query = new URLSearchParams({ vessel, camera: camera.value, width: '640', height: '480', mission: mission.name });
        const response = await mission.get(`/render?${query}`);
        if (!response.ok) {
          const error = await response.json().catch(() => ({}));
          stamp.textContent = ` ${response.status} ${error.code ?? ''}: ${error.message ?? ''}`;
          return;
        }
        const next = URL.createObjectURL(await response.blob());
        img.src = next;
        if (url) URL.revokeObjectURL(url);
        url = next;
        img.dataset.tick = response.headers.get('X-DRM1-Tick');
        stamp.textContent = ` tick ${img.dataset.tick}`;
      }, PICTURE_PERIOD_MS);
      return () => {
        stop();
        if (url) URL.revokeObjectURL(url);
      };
    }
  });
}
