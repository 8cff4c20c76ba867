// The form a server with a users file needs before the application starts: the user's name and
// the token `drm1-server user-add` printed for it. It stays on the page until the server takes
// them (each refusal's message is shown above it), then goes.

import { h } from './dom.js';

/// Resolves with `{ name, token }` once the form is sent; `message` says why it is asked.
export function askForCredentials(message, { root = document.body } = {}) {
  root.querySelector('.drm1-login')?.remove();
  return new Promise((resolve) => {
    const name = h('input', { name: 'name', autocomplete: 'username', required: true, spellcheck: 'false' });
    const token = h('input', { name: 'token', type: 'password', autocomplete: 'current-password', required: true });
    const form = h('form', {
      class: 'drm1-login',
      onsubmit(e) {
        e.preventDefault();
        form.remove();
        resolve({ name: name.value.trim(), token: token.value.trim() });
      }
    },
    h('p', { class: 'drm1-login-why' }, 'This mission server admits its users only. ', message),
    h('label', {}, 'Name ', name),
    h('label', {}, 'Token ', token),
    h('button', { type: 'submit' }, 'Connect'));
    root.append(form);
    name.focus();
  });
}
