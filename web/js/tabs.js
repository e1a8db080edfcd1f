// An ARIA tab list: arrow keys, Home and End move between tabs (roving tabindex), Enter/Space or
// a click selects. `items` are {id, label, title}; onSelect(id) is called on every change.

import { h } from './dom.js';

export function tabList(items, { label, selected, onSelect, controls }) {
  const list = h('div', { role: 'tablist', 'aria-label': label, class: 'tabs' });
  const buttons = items.map((item) => h('button', {
    type: 'button', role: 'tab', id: `${controls}-tab-${item.id}`, 'aria-controls': controls,
    title: item.title, dataset: { tab: item.id },
    onclick: () => select(item.id, true),
  }, item.label));
  list.append(...buttons);

  function select(id, notify) {
    for (const button of buttons) {
      const on = button.dataset.tab === id;
      button.setAttribute('aria-selected', String(on));
      button.tabIndex = on ? 0 : -1;
    }
    if (notify) onSelect(id);
  }

  list.addEventListener('keydown', (event) => {
    const index = buttons.indexOf(document.activeElement);
    if (index < 0) return;
    const next = { ArrowRight: index + 1, ArrowLeft: index - 1, Home: 0, End: buttons.length - 1 }[event.key];
    if (next === undefined) return;
    event.preventDefault();
    const button = buttons[(next + buttons.length) % buttons.length];
    button.focus();
    select(button.dataset.tab, true);
  });

  select(selected, false);
  return { element: list, select: (id) => select(id, false) };
}
