// The researcher's console of `ersa lab` (docs/lab.md): the training page as a viewer (it sees
// the participant's cell, program and feedback) with a panel to answer hint requests in one's own
// words or with the simulated researcher's diagnosis, note observations with a time stamp, and end
// the task or the session. Inert unless lab.js found a key and the server says this is the console.
'use strict';
(function () {
  const L = window.ersaLab;
  if (!L) return;
  L.hintRequests = [];
  L.console = null;
  let panel = null;
  const el = (tag, attrs, ...kids) => {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'onclick') e.onclick = v; else if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    for (const c of kids) if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    return e;
  };
  function build() {
    if (panel) return;
    panel = el('div', { id: 'console-panel' },
      el('h2', { text: 'Researcher' }),
      el('div', { id: 'console-status' }),
      el('div', { id: 'console-request' }),
      el('textarea', { id: 'console-hint-text', rows: '3', placeholder: 'a hint in your own words' }),
      el('div', { class: 'console-row' },
        el('button', { id: 'console-hint', onclick: () => {
          const t = document.getElementById('console-hint-text');
          if (t.value.trim()) { L.send({ type: 'console', action: 'hint', text: t.value.trim() }); t.value = ''; }
        } }, 'Send hint'),
        el('button', { id: 'console-suggested', onclick: () => L.send({ type: 'console', action: 'hint', suggested: true }) }, 'Send the diagnosis')),
      el('textarea', { id: 'console-note-text', rows: '2', placeholder: 'an observation' }),
      el('div', { class: 'console-row' },
        el('button', { id: 'console-note', onclick: () => {
          const t = document.getElementById('console-note-text');
          if (t.value.trim()) { L.send({ type: 'console', action: 'note', text: t.value.trim() }); t.value = ''; }
        } }, 'Note'),
        el('button', { id: 'console-end-task', onclick: () => L.send({ type: 'console', action: 'end_task' }) }, 'End the task'),
        el('button', { id: 'console-end', onclick: () => L.send({ type: 'console', action: 'end' }) }, 'End the session')),
      el('ol', { id: 'console-notes' }));
    // At the top of the side panel (the keypad is hidden for the console): the cell stays in view.
    const side = document.getElementById('side');
    if (side) side.insertBefore(panel, side.firstChild); else document.body.appendChild(panel);
  }
  function status() {
    const s = document.getElementById('console-status');
    if (!s || !L.lab) return;
    const c = L.console || { hints: 0, open_requests: 0, participant_connected: false, hints_by_kind: {} };
    const kinds = Object.entries(c.hints_by_kind || {}).map(([k, v]) => `${k} ${v}`).join(', ');
    s.textContent = `Participant ${L.lab.participant} (${c.participant_connected ? 'connected' : 'not connected'}) · ` +
      `phase ${L.lab.phase.index + 1}/${L.lab.phase.count}: ${L.lab.phase.id} · task hints ${c.hints}${kinds ? ' (' + kinds + ')' : ''}` +
      (L.lab.outcome ? ` · ${L.lab.outcome}` : '');
  }
  L.listeners.push(m => {
    if (m.type === 'lab' && m.role === 'researcher') { build(); status(); }
    if (L.role !== 'researcher') return;
    if (m.type === 'console') {
      L.console = m;
      status();
      const r = document.getElementById('console-request');
      if (m.open_requests === 0) r.textContent = '';
      document.getElementById('console-notes').replaceChildren(...m.notes.map(n => el('li', { text: `${n.utc} [${n.phase}] ${n.text}` })));
    } else if (m.type === 'hint_request') {
      L.hintRequests.push(m);
      const r = document.getElementById('console-request');
      r.replaceChildren(el('b', { text: `Hint request ${m.request} at ${m.t.toFixed(0)} s.` }), ' The diagnosis: ',
        el('i', { text: `${m.suggestion_kind.replace(/_/g, ' ')}: ${m.suggestion}` }));
    }
  });
})();
