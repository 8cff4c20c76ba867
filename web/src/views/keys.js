// The key panel: the vessel class's key table (`help` with the vessel) as buttons, a claim and
// release for the pilot, and each key's answer: the `ok` (the tick it applies at) or the error,
// then the `key_applied` the world sends (accepted or not, and its message).

import { TYPES } from '../ids.js';
import { h, viewProvider } from './dom.js';

export function keyLabel(k) {
  return `${k.ctrl ? 'ctrl+' : ''}${k.shift ? 'shift+' : ''}${k.key}`;
}

export function keyPanelView(openmct, mission) {
  return viewProvider(openmct, {
    key: 'drm1.keys',
    name: 'Key panel',
    cssClass: 'icon-command',
    types: [TYPES.keys, TYPES.vessel],
    create(domainObject, element) {
      const vessel = domainObject.drm1.vessel;
      const connection = mission.connection;
      const owner = h('span', { class: 'drm1-owner' });
      const log = h('ol', { class: 'drm1-key-log', reversed: true });
      const grid = h('div', { class: 'drm1-key-grid' });
      const note = (text, attrs = {}) => {
        const item = h('li', attrs, text);
        log.prepend(item);
        return item;
      };
      const showOwner = () => {
        const o = mission.record(vessel)?.owner ?? null;
        const me = connection.welcome?.claims?.includes(vessel) || o === connection.name;
        owner.textContent = o ? `owner: ${o}${me ? ' (you)' : ''}` : 'owner: nobody (claim it to fly it)';
        owner.dataset.owner = o ?? '';
      };
      const claim = async (type) => {
        const reply = await connection.request({ type, vessel });
        const ok = reply.type === 'ok';
        note(ok ? `${type}: ${type === 'claim' ? `owner ${reply.owner}` : 'released'}` : `${type}: ${reply.code}: ${reply.message}`, {
          class: ok ? 'drm1-ok' : 'drm1-error',
          'data-claim': type,
          'data-ok': String(ok)
        });
        await mission.refreshList();
        showOwner();
      };
      const press = async (k) => {
        const label = keyLabel(k);
        const reply = await connection.request({ type: 'key', vessel, key: k.key, shift: k.shift, ctrl: k.ctrl });
        if (reply.type !== 'ok') {
          note(`${label}: ${reply.code}: ${reply.message}`, { class: 'drm1-error', 'data-key': label, 'data-code': reply.code });
          return;
        }
        const item = note(`${label}: sent, applies at tick ${reply.tick}`, { class: 'drm1-pending', 'data-key': label, 'data-ref': reply.id });
        pending.set(reply.id, { item, label });
      };
      const pending = new Map();
      const offApplied = connection.on('key_applied', (m) => {
        const p = pending.get(m.ref);
        if (!p) return;
        pending.delete(m.ref);
        p.item.textContent = `${p.label}: ${m.accepted ? 'applied' : 'refused'} at tick ${m.tick}: ${m.message}`;
        p.item.className = `drm1-key-applied ${m.accepted ? 'drm1-ok' : 'drm1-error'}`;
        p.item.dataset.accepted = String(m.accepted);
        p.item.dataset.message = m.message;
      });
      const offState = mission.onState(() => showOwner());
      element.append(
        h('div', { class: 'drm1-panel drm1-keys', 'data-vessel': vessel },
          h('div', { class: 'drm1-toolbar' },
            h('button', { class: 'c-button drm1-claim', onclick: () => claim('claim') }, 'Claim'),
            h('button', { class: 'c-button drm1-release', onclick: () => claim('release') }, 'Release'),
            owner),
          grid,
          h('h3', {}, 'Answers'),
          log)
      );
      showOwner();
      connection.request({ type: 'help', vessel }).then((help) => {
        if (help.type !== 'ok') {
          grid.append(h('p', { class: 'drm1-error' }, `${help.code}: ${help.message}`));
          return;
        }
        grid.dataset.class = help.class;
        for (const k of help.keys) {
          const label = keyLabel(k);
          grid.append(
            h('button', { class: 'c-button drm1-key', 'data-key': label, title: k.description, onclick: () => press(k) },
              h('span', { class: 'drm1-key-cap' }, label),
              h('span', { class: 'drm1-key-text' }, k.description))
          );
        }
      });
      return () => {
        offApplied();
        offState();
      };
    }
  });
}
