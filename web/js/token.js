// The API token for writes (HEM_API_TOKEN): when the server is reached off loopback, every
// write needs "Authorization: Bearer <token>". Asked for in a dialog on the first 401, kept for
// the browser session only.

import { h } from './dom.js';

const key = 'hem-api-token';

export const storedToken = () => sessionStorage.getItem(key);

// Resolves with the token typed, or null when the person cancels.
export function askToken(message) {
  return new Promise((resolve) => {
    const input = h('input', { type: 'password', id: 'api-token', autocomplete: 'current-password', required: true });
    const dialog = h('dialog', { class: 'token-dialog', 'aria-labelledby': 'token-title' },
      h('form', { method: 'dialog' },
        h('h2', { id: 'token-title' }, 'API token needed'),
        h('p', {}, message),
        h('div', { class: 'field' }, h('label', { for: 'api-token' }, 'token (the server\'s HEM_API_TOKEN)'), input),
        h('div', { class: 'actions' },
          h('button', { type: 'submit', class: 'primary', value: 'ok' }, 'Send with the token'),
          h('button', { type: 'submit', value: 'cancel', formnovalidate: true }, 'Cancel'))));
    dialog.addEventListener('close', () => {
      const token = dialog.returnValue === 'ok' && input.value ? input.value : null;
      if (token) sessionStorage.setItem(key, token);
      dialog.remove();
      resolve(token);
    });
    document.body.append(dialog);
    dialog.showModal();
    input.focus();
  });
}
