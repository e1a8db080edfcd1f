// A small Markdown renderer for the help pages (docs/*.md), made of DOM nodes, never of HTML
// text, so that nothing in a page can run. It knows what the docs use: headings, paragraphs,
// lists, fenced code, tables, block quotes, and inline code, emphasis and links. Links to
// another page of docs/ (name.md) become the dashboard's #/help/name.

import { h } from './dom.js';

const helpHref = (href) => {
  const page = /^(?:\.\/)?([a-z0-9-]+)\.md(?:#.*)?$/.exec(href);
  return page ? `#/help/${page[1]}` : href;
};

// Inline spans: `code`, **strong**, *em*, [text](href). Code first: nothing inside it is markup.
export function inline(text) {
  const out = [];
  // Emphasis only between non-word characters: K*td − K*el is a formula, not emphasis.
  const pattern = /`([^`]+)`|(?<![\w*])\*\*([^*]+)\*\*(?![\w*])|(?<![\w*])\*([^*\s][^*]*?)\*(?![\w*])|\[([^\]]+)\]\(([^)\s]+)\)/g;
  let last = 0;
  for (const m of text.matchAll(pattern)) {
    if (m.index > last) out.push(text.slice(last, m.index));
    if (m[1] !== undefined) out.push(h('code', {}, m[1]));
    else if (m[2] !== undefined) out.push(h('strong', {}, inline(m[2])));
    else if (m[3] !== undefined) out.push(h('em', {}, inline(m[3])));
    else out.push(h('a', { href: helpHref(m[5]) }, inline(m[4])));
    last = m.index + m[0].length;
  }
  if (last < text.length) out.push(text.slice(last));
  return out;
}

const cells = (line) => line.trim().replace(/^\|/, '').replace(/\|$/, '').split(/(?<!\\)\|/)
  .map((c) => c.trim().replace(/\\\|/g, '|'));

const isBlockStart = (line) => /^(#{1,6} |```|\s*[-*] |\s*\d+\. |\||> )/.test(line);

// Markdown text -> an array of block elements.
export function renderMarkdown(text) {
  const lines = text.replace(/\r\n/g, '\n').split('\n');
  const blocks = [];
  let i = 0;
  while (i < lines.length) {
    const line = lines[i];
    if (!line.trim() || /^<!--.*-->$/.test(line.trim())) { i += 1; continue; }
    const heading = /^(#{1,6}) (.*)$/.exec(line);
    if (heading) {
      blocks.push(h(`h${Math.min(heading[1].length + 1, 6)}`, {}, inline(heading[2])));
      i += 1;
    } else if (line.startsWith('```')) {
      const language = line.slice(3).trim();
      const body = [];
      for (i += 1; i < lines.length && !lines[i].startsWith('```'); i += 1) body.push(lines[i]);
      i += 1;
      blocks.push(h('pre', { 'data-language': language || null }, h('code', {}, body.join('\n'))));
    } else if (line.startsWith('|')) {
      const rows = [];
      for (; i < lines.length && lines[i].startsWith('|'); i += 1) rows.push(cells(lines[i]));
      const [head, , ...body] = rows;
      blocks.push(h('div', { class: 'table-scroll' }, h('table', {},
        h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, inline(c))))),
        h('tbody', {}, body.map((r) => h('tr', {}, r.map((c) => h('td', {}, inline(c)))))))));
    } else if (/^\s*([-*]|\d+\.) /.test(line)) {
      const ordered = /^\s*\d+\. /.test(line);
      const items = [];
      for (; i < lines.length && lines[i].trim(); i += 1) {
        const item = /^\s*(?:[-*]|\d+\.) (.*)$/.exec(lines[i]);
        if (item) items.push(item[1]);
        else if (items.length) items[items.length - 1] += ` ${lines[i].trim()}`;
      }
      blocks.push(h(ordered ? 'ol' : 'ul', {}, items.map((t) => h('li', {}, inline(t)))));
    } else if (line.startsWith('> ')) {
      const quote = [];
      for (; i < lines.length && lines[i].startsWith('> '); i += 1) quote.push(lines[i].slice(2));
      blocks.push(h('blockquote', {}, renderMarkdown(quote.join('\n'))));
    } else if (/^ {4}/.test(line)) {
      const body = [];
      for (; i < lines.length && (/^ {4}/.test(lines[i]) || !lines[i].trim()); i += 1) body.push(lines[i].slice(4));
      while (body.length && !body[body.length - 1].trim()) body.pop();
      blocks.push(h('pre', {}, h('code', {}, body.join('\n'))));
    } else {
      const paragraph = [];
      for (; i < lines.length && lines[i].trim() && !isBlockStart(lines[i]); i += 1) paragraph.push(lines[i].trim());
      if (!paragraph.length) { paragraph.push(line.trim()); i += 1; }
      blocks.push(h('p', {}, inline(paragraph.join(' '))));
    }
  }
  return blocks;
}
