// The study protocol of `ersa lab` (docs/lab.md) over the training page: loaded before train.js,
// it does nothing without a page key in the address (?key=...), so `ersa train` and `ersa replay`
// are unchanged. With a key it adds the key to the page's WebSocket, takes the lab's own messages
// (docs/schemas/lab-messages.schema.json) and, for the participant, shows the protocol's pages
// (consent, introduction, questionnaires, thank-you) over the cell and a bar with the phase, its
// time and its button while the cell is in use. The researcher's panel is console.js.
'use strict';
(function () {
  const key = new URLSearchParams(location.search).get('key');
  if (!key) return;
  const L = window.ersaLab = { key, ws: null, role: null, lab: null, saved: [], dropped: [], listeners: [] };
  document.documentElement.classList.add('lab');

  // The page's socket, with the key (train.js opens it; the server refuses a socket without one).
  const Native = window.WebSocket;
  function LabSocket(url, protocols) {
    const u = url + (url.includes('?') ? '&' : '?') + 'key=' + encodeURIComponent(key);
    const ws = protocols === undefined ? new Native(u) : new Native(u, protocols);
    L.ws = ws;
    ws.addEventListener('message', ev => {
      if (typeof ev.data !== 'string') return;
      let m;
      try { m = JSON.parse(ev.data); } catch (e) { return; }
      if (m.type === 'lab') onLab(m);
      else if (m.type === 'saved') { L.saved.push(m); markSaved(m); }
      else if (m.type === 'dropped') L.dropped.push(m.reason);
      for (const f of L.listeners) f(m);
    });
    ws.addEventListener('close', () => { if (L.role === 'participant') showClosed(); });
    return ws;
  }
  LabSocket.prototype = Native.prototype;
  for (const k of ['CONNECTING', 'OPEN', 'CLOSING', 'CLOSED']) LabSocket[k] = Native[k];
  window.WebSocket = LabSocket;

  const send = obj => window.ersa && window.ersa.send(obj);
  L.send = send;

  // ------------------------------------------------------------------ the participant's pages
  let overlay = null, bar = null;
  function el(tag, attrs, ...kids) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (k === 'onclick') e.onclick = v; else if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
    }
    for (const c of kids) if (c) e.appendChild(typeof c === 'string' ? document.createTextNode(c) : c);
    return e;
  }
  function paragraphs(text) {
    const d = el('div', { class: 'lab-text' });
    for (const p of (text || '').split(/\n\s*\n/)) if (p.trim()) d.appendChild(el('p', { text: p.trim() }));
    return d;
  }
  function ensureUi() {
    if (overlay) return;
    overlay = el('div', { id: 'lab-overlay' });
    bar = el('div', { id: 'lab-bar' });
    document.body.appendChild(overlay);
    // The bar goes at the top of the side panel, not over the cell: the view is where the mouse guides the arm.
    const side = document.getElementById('side');
    if (side) side.insertBefore(bar, side.firstChild); else document.body.appendChild(bar);
  }
  const TRAINING = new Set(['tutorial', 'practice', 'task']);
  let timer = null, phaseT0 = 0, phaseElapsed = 0;

  function onLab(m) {
    L.lab = m;
    L.role = m.role;
    document.documentElement.classList.toggle('lab-participant', m.role === 'participant');
    document.documentElement.classList.toggle('lab-researcher', m.role === 'researcher');
    if (m.role !== 'participant') return;
    ensureUi();
    const p = m.phase;
    const training = TRAINING.has(p.kind);
    overlay.hidden = training;
    bar.hidden = !training;
    (training ? overlay : bar).replaceChildren();  // a hidden page keeps no buttons of its own
    document.documentElement.classList.toggle('lab-training', training);
    if (training) showBar(m); else showPage(m);
  }

  function showBar(m) {
    const p = m.phase;
    phaseT0 = Date.now(); phaseElapsed = p.elapsed_s;
    const label = p.kind === 'task' ? 'I am done' : 'Continue';
    bar.replaceChildren(
      el('span', { class: 'lab-phase', text: `${p.index + 1}/${p.count} · ${p.title}` }),
      el('span', { class: 'lab-instr', text: p.text }),
      el('span', { id: 'lab-time' }),
      el('button', { id: 'lab-next', onclick: () => send({ type: 'lab', action: 'next' }) }, label));
    if (p.kind === 'task') {
      const fb = document.getElementById('feedback');
      if (fb && bar.dataset.phase !== p.id) fb.replaceChildren();  // the practice's feedback is not the task's
    }
    bar.dataset.phase = p.id;
    clearInterval(timer);
    const tick = () => {
      const t = document.getElementById('lab-time');
      if (!t) return;
      if (!(p.time_limit_s > 0)) { t.textContent = ''; return; }
      const left = Math.max(0, p.time_limit_s - phaseElapsed - (Date.now() - phaseT0) / 1000);
      t.textContent = `${Math.floor(left / 60)}:${String(Math.floor(left % 60)).padStart(2, '0')} left`;
    };
    tick();
    timer = setInterval(tick, 1000);
  }

  function showPage(m) {
    clearInterval(timer);
    const p = m.phase;
    const box = el('div', { class: 'lab-page', id: 'lab-page-' + p.kind });
    box.appendChild(el('div', { class: 'lab-study', text: `${m.title} · participant ${m.participant} · ${p.index + 1}/${p.count}` }));
    box.appendChild(el('h1', { text: p.title }));
    box.appendChild(paragraphs(p.text));
    if (p.kind === 'consent') {
      box.appendChild(el('div', { class: 'lab-buttons' },
        el('button', { id: 'lab-agree', onclick: () => send({ type: 'lab', action: 'consent', agree: true }) }, m.agree),
        el('button', { id: 'lab-decline', onclick: () => send({ type: 'lab', action: 'consent', agree: false }) }, m.decline)));
    } else if (p.kind === 'questionnaire') {
      box.appendChild(questionnaireForm(m.questionnaire, m.answers));
    } else if (p.kind !== 'thanks') {
      box.appendChild(el('div', { class: 'lab-buttons' }, el('button', { id: 'lab-next', onclick: () => send({ type: 'lab', action: 'next' }) }, 'Continue')));
    }
    overlay.replaceChildren(box);
    overlay.scrollTop = 0;
  }

  // One row per item: the scale's values as radio buttons between the anchors; an answer is sent
  // (and written by the server) when it is given, and marked when the server says it is saved.
  function questionnaireForm(q, answers) {
    const form = el('div', { class: 'lab-q', id: 'lab-q-' + q.id });
    const values = [];
    for (let v = q.scale.min; v <= q.scale.max + 1e-9; v += q.scale.step) values.push(Math.round(v * 1e6) / 1e6);
    q.items.forEach((it, n) => {
      const row = el('div', { class: 'lab-item', id: `lab-item-${it.id}` });
      row.appendChild(el('div', { class: 'lab-item-text', text: `${n + 1}. ${it.text}` }));
      const scale = el('div', { class: 'lab-scale' + (values.length > 7 ? ' lab-scale-wide' : '') });
      scale.appendChild(el('span', { class: 'lab-anchor', text: it.low }));
      for (const v of values) {
        const id = `lab-${it.id}-${v}`;
        const input = el('input', { type: 'radio', name: `lab-${it.id}`, id, value: String(v), title: String(v) });
        if (answers && answers[it.id] === v) input.checked = true;
        input.onchange = () => { row.classList.remove('saved'); send({ type: 'lab', action: 'answer', questionnaire: q.id, item: it.id, value: v }); };
        scale.appendChild(el('label', { for: id, class: 'lab-value' }, input, values.length > 7 ? '' : String(v)));
      }
      scale.appendChild(el('span', { class: 'lab-anchor', text: it.high }));
      row.appendChild(scale);
      if (answers && typeof answers[it.id] === 'number') row.classList.add('saved');
      form.appendChild(row);
    });
    const note = el('div', { class: 'lab-missing', id: 'lab-missing' });
    let confirmed = false;
    const next = el('button', { id: 'lab-next', onclick: () => {
      const open = q.items.filter(it => !document.querySelector(`input[name="lab-${it.id}"]:checked`)).length;
      if (open > 0 && !confirmed) {
        note.textContent = `${open} item(s) not answered: press Continue again to go on without them.`;
        confirmed = true;
        return;
      }
      send({ type: 'lab', action: 'next' });
    } }, 'Continue');
    form.appendChild(el('div', { class: 'lab-buttons' }, next));
    form.appendChild(note);
    return form;
  }
  function markSaved(m) {
    const row = document.getElementById(`lab-item-${m.item}`);
    if (row) row.classList.add('saved');
  }
  function showClosed() {
    ensureUi();
    overlay.hidden = false;
    overlay.replaceChildren(el('div', { class: 'lab-page' }, el('h1', { text: 'Connection lost' }),
      el('p', { text: 'Your answers so far are saved. Reload the page to continue where you were.' })));
  }
})();
