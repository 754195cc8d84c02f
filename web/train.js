// The training page (docs/training.md): draws the cell from the server's streamed poses, turns
// mouse drags on the gripper into the hand's target, sends buttons, shows feedback, the program
// diagram, the tutorial, hints and the score. All physics and programming happen on the server.
'use strict';
(function () {
  // The keypad: the programmer's buttons are the server's (hello.buttons, taken from the command
  // table the programmer, the operator and the protocol share); the page adds its own HINT and
  // SCORE. Only how a button looks is the page's: a name the page does not know still gets a
  // button, labelled with its name and the next free digit.
  const BUTTON_LOOK = {
    OBJECT: { icon: '◎', key: '1' },
    GRIPPER: { icon: '⊐⊏', key: '2' },
    BRANCH: { icon: '◇', key: '3' },
    VARIABLE: { icon: 'x₁', key: '4' },
    UNDO: { icon: '↶', key: '5' },
    RUN: { icon: '▶', key: '6' },
    HINT: { icon: '?', key: '7', label: 'Ask for a hint', short: 'Hint?' },
    SCORE: { icon: '★', key: '8', label: 'Score' },
    // Rolls a loop body demonstrated twice (offered as "loop detected"; docs/programming.md).
    LOOP: { icon: '⟲', key: '9', label: 'Roll the loop shown twice', short: 'LOOP' },
  };
  const PAGE_ACTIONS = ['HINT', 'SCORE'];
  let BUTTONS = [];
  const TWIST_PER_WHEEL = 0.0015;  // rad per wheel delta unit (one notch = 100 -> 0.15 rad)
  const TWIST_PER_KEY = 0.12;      // rad per Q/E press
  const TWIST_MAX = 1.5;
  const TILT_NOD = 1.2;            // rad asked while R is held (the mouse hand's torque cap reaches less than half: a 30 deg nod)
  const TILT_RAMP_S = 0.4;         // the nod goes out and back this smoothly (a jump would drag the tip along)
  const GRAB_RADIUS = 0.2;         // m from the TCP: a press farther away is not on the gripper

  // ---------------------------------------------------------------- state shared with tests
  const E = window.ersa = {
    ready: false, role: null, state: null, feedback: [], log: [], tutorial: null, program: null,
    score: null, hint: null, latencies: [], ackLatencies: [], stateCount: 0, wristCount: 0, grabbed: false,
  };

  // ---------------------------------------------------------------- three.js view
  const view = document.getElementById('view');
  const renderer = new THREE.WebGLRenderer({ antialias: false });
  renderer.setPixelRatio(1);
  renderer.setClearColor(0xb8c4d0);
  view.insertBefore(renderer.domElement, view.firstChild);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(45, 1, 0.02, 20);
  camera.up.set(0, 0, 1);
  camera.position.set(1.75, 0.55, 1.05);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1.5, 1.0, 2.5);
  scene.add(sun);
  const marker = new THREE.Mesh(new THREE.SphereGeometry(0.008, 12, 8), new THREE.MeshBasicMaterial({ color: 0xff3030 }));
  marker.visible = false;
  scene.add(marker);

  // Depth cues (one oblique view gives no sense of height): a drop line from the TCP straight down
  // to whatever is below it, a shadow disc where it lands, and the heights in #depth. The world
  // frame's origin is on the table top (docs/formats/scenario.md), so z is the height above it.
  const dropGeometry = new THREE.BufferGeometry();
  dropGeometry.setAttribute('position', new THREE.Float32BufferAttribute([0, 0, 0, 0, 0, 0], 3));
  const dropLine = new THREE.Line(dropGeometry, new THREE.LineBasicMaterial({ color: 0xd02020 }));
  const shadow = new THREE.Mesh(new THREE.CircleGeometry(0.018, 24),
                                new THREE.MeshBasicMaterial({ color: 0x000000, transparent: true, opacity: 0.35, depthWrite: false }));
  dropLine.visible = shadow.visible = false;
  dropLine.userData.cue = shadow.userData.cue = true;
  scene.add(dropLine, shadow);
  const depthEl = document.getElementById('depth');
  const downRay = new THREE.Raycaster();
  downRay.far = 3;
  function updateDepthCues(s) {
    const tcp = new THREE.Vector3(...s.tcp);
    // Nearest surface straight below the TCP among the cell and the objects (not the robot).
    scene.updateMatrixWorld();  // the poses just set (a render would do it, but it comes later)
    downRay.set(tcp, new THREE.Vector3(0, 0, -1));
    const hits = downRay.intersectObjects(objects.filter((o, k) => o && (k < staticCount || k >= staticCount + robotCount)));
    const hit = hits.find(h => h.point.z < tcp.z);
    const below = hit ? hit.point : new THREE.Vector3(tcp.x, tcp.y, 0);
    const isObject = hit && objects.indexOf(hit.object) >= staticCount + robotCount;
    const onTable = !hit || below.z < 0.002;  // the table top or the tape on it
    const pos = dropGeometry.attributes.position;
    pos.setXYZ(0, tcp.x, tcp.y, tcp.z); pos.setXYZ(1, below.x, below.y, below.z + 0.0008); pos.needsUpdate = true;
    dropGeometry.computeBoundingSphere();
    shadow.position.set(below.x, below.y, below.z + 0.0008);
    dropLine.visible = shadow.visible = true;
    const cm = v => (v * 100).toFixed(1) + ' cm';
    const what = isObject ? 'the object below' : 'the fixture below';
    const text = `TCP ${cm(tcp.z)} above the table` + (onTable ? '' : ` · ${cm(tcp.z - below.z)} above ${what}`);
    E.depth = { table: tcp.z, below: onTable ? null : tcp.z - below.z, object: !!isObject, text };
    setDisplay(depthEl, 'block');
    setText(depthEl, text);
  }

  // The second view (key V): a side view (from the operator's right, x across, z up) or a top
  // view, orthographic and centred on the TCP, in the view's top-right corner.
  const PIP_MODES = ['side', 'top', 'off'];
  let pipMode = 'side';
  const PIP_W = 300, PIP_H = 220, PIP_SPAN = 0.6;  // CSS pixels; metres across
  const pipCamera = new THREE.OrthographicCamera(-PIP_SPAN / 2, PIP_SPAN / 2, PIP_SPAN / 2 * PIP_H / PIP_W, -PIP_SPAN / 2 * PIP_H / PIP_W, 0.01, 10);
  function placePipCamera() {
    const c = E.state ? new THREE.Vector3(...E.state.tcp) : new THREE.Vector3(0.4, 0, 0.3);
    // Top: 0.6 m across about the TCP. Side: from the table top to above the TCP (the height
    // is what the side view is for), 0.25 m high at least.
    let hh = PIP_SPAN * PIP_H / PIP_W;
    if (pipMode === 'top') { pipCamera.up.set(-1, 0, 0); pipCamera.position.set(c.x, c.y, c.z + 3); }
    else { hh = Math.max(0.25, c.z + 0.12); c.z = hh / 2 - 0.04; pipCamera.up.set(0, 0, 1); pipCamera.position.set(c.x, c.y + 3, c.z); }
    const hw = hh * PIP_W / PIP_H;
    pipCamera.left = -hw / 2; pipCamera.right = hw / 2; pipCamera.top = hh / 2; pipCamera.bottom = -hh / 2;
    pipCamera.updateProjectionMatrix();
    pipCamera.lookAt(c);
  }
  function setPip(mode) {
    pipMode = mode;
    const b = document.getElementById('pip-toggle');
    if (b) b.textContent = mode === 'off' ? 'second view: off' : mode + ' view';
    E.pip = mode;
    dirty = true;
  }
  // The wrist image at its size or larger (key W).
  let wristLarge = false;
  function setWristLarge(on) {
    wristLarge = on;
    const b = document.getElementById('wrist-toggle');
    if (b) b.textContent = on ? 'wrist: smaller' : 'wrist: larger';
    E.wristLarge = on;
    layoutHud(view.clientWidth, view.clientHeight);
    dirty = true;
  }

  let dirty = true;
  let geometries = [], objects = [], staticCount = 0, robotCount = 0;
  function buildMeshes(msg) {
    geometries = msg.meshes.map(m => {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(m.p, 3));
      g.setAttribute('normal', new THREE.Float32BufferAttribute(m.n, 3));
      g.setIndex(m.i);
      return g;
    });
    staticCount = msg.static_count;
    robotCount = msg.robot_count;
  }
  // Returns whether anything drawn changed: a state of a resting cell needs no new frame (a
  // software-GL browser spends a core on each one, and that CPU is what the next drag waits for).
  function applyDrawables(d) {
    let changed = d.length !== objects.length;
    for (let k = 0; k < d.length; ++k) {
      const e = d[k];
      let o = objects[k];
      const last = o && o.userData.last;
      if (last && last.length === e.length && last.every((v, i) => v === e[i])) continue;
      changed = true;
      if (!o || o.userData.mesh !== e[0]) {
        if (o) scene.remove(o);
        const mat = new THREE.MeshLambertMaterial({ color: new THREE.Color(e[11], e[12], e[13]) });
        if (e[14] < 1) { mat.transparent = true; mat.opacity = e[14]; }
        o = new THREE.Mesh(geometries[e[0]], mat);
        o.userData.mesh = e[0];
        o.userData.robot = k >= staticCount && k < staticCount + robotCount;
        objects[k] = o;
        scene.add(o);
      }
      o.position.set(e[1], e[2], e[3]);
      o.quaternion.set(e[4], e[5], e[6], e[7]);
      o.scale.set(e[8], e[9], e[10]);
      o.material.color.setRGB(e[11], e[12], e[13]);
      o.userData.last = e;
    }
    for (let k = d.length; k < objects.length; ++k) if (objects[k]) scene.remove(objects[k]);
    objects.length = d.length;
    return changed;
  }

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    layoutHud(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);

  // ---------------------------------------------------------------- connection
  let ws = null, seq = 0;
  function send(obj) {
    if (!ws || ws.readyState !== 1) return false;
    obj.seq = ++seq;
    ws.send(JSON.stringify(obj));
    return true;
  }
  E.sendRaw = text => ws && ws.send(text);  // tests: malformed input
  E.send = send;

  function connect() {
    ws = new WebSocket((location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws');
    ws.binaryType = 'blob';
    ws.onmessage = ev => {
      if (typeof ev.data !== 'string') return showWrist(ev.data);
      const m = JSON.parse(ev.data);
      const h = HANDLERS[m.type];
      if (h) h(m);
    };
    ws.onclose = () => { setStatus('disconnected from the server'); E.ready = false; };
  }

  // The wrist image (JPEG in a binary frame), drawn in the view's bottom-left corner as a
  // textured quad of a second, screen-space scene (an HTML element over the WebGL canvas is
  // mis-composited by headless chromium's software GL).
  const hud = new THREE.Scene();
  const hudCamera = new THREE.OrthographicCamera(0, 1, 1, 0, -1, 1);
  const wristTexture = new THREE.Texture();
  wristTexture.minFilter = THREE.LinearFilter;
  wristTexture.generateMipmaps = false;
  const WRIST_W = 240, WRIST_H = 180, WRIST_LARGE = 2.5, MARGIN = 8;
  const wristFrame = new THREE.Mesh(new THREE.PlaneBufferGeometry(1, 1), new THREE.MeshBasicMaterial({ color: 0x444444 }));
  const wristQuad = new THREE.Mesh(new THREE.PlaneBufferGeometry(1, 1), new THREE.MeshBasicMaterial({ map: wristTexture }));
  wristQuad.visible = wristFrame.visible = false;
  hud.add(wristFrame, wristQuad);
  function layoutHud(w, h) {
    hudCamera.right = w; hudCamera.top = h; hudCamera.updateProjectionMatrix();
    // Larger: up to 2.5 times, within the view.
    const k = wristLarge ? Math.max(1, Math.min(WRIST_LARGE, (w - 2 * MARGIN) / WRIST_W, (h - 60) / WRIST_H)) : 1;
    const ww = WRIST_W * k, wh = WRIST_H * k;
    wristQuad.scale.set(ww, wh, 1);
    wristQuad.position.set(MARGIN + ww / 2, MARGIN + wh / 2, 0);
    wristFrame.scale.set(ww + 4, wh + 4, 1);
    wristFrame.position.set(MARGIN + ww / 2, MARGIN + wh / 2, -0.5);
    E.wristRect = { w: ww, h: wh };
  }
  function showWrist(blob) {
    const img = new Image();
    const url = URL.createObjectURL(blob);
    img.onload = () => {
      URL.revokeObjectURL(url);
      wristTexture.image = img;
      wristTexture.needsUpdate = true;
      wristQuad.visible = wristFrame.visible = true;
      dirty = true;
      E.wristCount++;
    };
    img.src = url;
  }

  const statusEl = document.getElementById('status');
  // Only real changes touch the DOM: states come 100 times a second, and each DOM change costs a
  // style, layout and paint pass that delays the next message.
  function setText(el, s) { if (el.textContent !== s) el.textContent = s; }
  function setDisplay(el, v) { if (el.style.display !== v) el.style.display = v; }
  function setStatus(s) { setText(statusEl, s); }

  // Latency: from the first mouse event that moves a still hand to the first state showing the TCP moved.
  let pendingMotion = null;  // {t0, tcp}

  const HANDLERS = {
    hello(m) {
      E.role = m.role; E.scenario = m.scenario;
      buildKeypad(m.buttons || []);
      addGestureReminders(m.gestures || []);
      if (m.replay) startReplay(m.replay); else showTutorial(m.tutorial);
    },
    role(m) { E.role = m.role; },
    released(m) {  // the robot moved by itself: the hand was taken off the gripper
      if (grab) { grab = null; E.grabbed = false; marker.visible = false; orbit.enabled = true; dirty = true; }
      addFeedback('log', 'released', 'hand off: ' + m.reason);
    },
    scene(m) { buildMeshes(m); },
    state(m) {
      if (!geometries.length) return;  // the scene message comes first
      E.state = m;
      E.stateCount++;
      { const now = performance.now(); if (E.lastStateAt !== undefined) { const g = (E.stateGaps = E.stateGaps || []); g.push(now - E.lastStateAt); if (g.length > 5000) g.splice(0, g.length - 5000); } E.lastStateAt = now; }
      if (applyDrawables(m.d)) { dirty = true; updateDepthCues(m); }
      if (pendingMotion) {
        const d = Math.hypot(m.tcp[0] - pendingMotion.tcp[0], m.tcp[1] - pendingMotion.tcp[1], m.tcp[2] - pendingMotion.tcp[2]);
        if (pendingMotion.seq && m.seq >= pendingMotion.seq && pendingMotion.ack === undefined) { pendingMotion.ack = performance.now() - pendingMotion.t0; (E.latencyParts = E.latencyParts || []).push({ handler: pendingMotion.th - pendingMotion.t0, round_trip: performance.now() - pendingMotion.th, ev: E.moveEvent }); }
        if (d > 0.0002) {
          E.latencies.push(performance.now() - pendingMotion.t0);
          E.ackLatencies.push(pendingMotion.ack === undefined ? NaN : pendingMotion.ack);
          pendingMotion = null;
        }
      }
      const warn = document.getElementById('warn');
      if (m.behind) { setDisplay(warn, 'block'); setText(warn, 'the simulation cannot keep up with real time'); }
      else if (m.running) { setDisplay(warn, 'block'); setText(warn, 'the robot is moving by itself'); }
      else setDisplay(warn, 'none');
      if (m.replay) showReplayState(m.replay);
      else setStatus(`t = ${m.t.toFixed(1)} s · ${E.role === 'hand' ? 'you guide the arm' : 'viewer only (another page has the hand)'}` +
                     (m.grabbed ? ` · hand force ${Math.hypot(...m.force).toFixed(0)} N` : ''));
      E.ready = true;
    },
    feedback(m) { addFeedback(m.event.kind, m.event.code, m.event.message); E.feedback.push(m.event); },
    dropped(m) { addFeedback('log', 'dropped', 'message dropped: ' + m.reason); E.log.push(m.reason); },
    program(m) {
      E.program = m;
      const dia = document.getElementById('diagram');
      dia.innerHTML = m.svg || '';
      diagramShown();
      // A replayed session draws the program as it was at the slider's time (one of its versions).
      const version = E.replay && m.versions > 1 ? ` · as it was at ${m.version_t.toFixed(1)} s (version ${m.version + 1} of ${m.versions})` : '';
      document.getElementById('program-info').textContent = m.states ? `${m.states} states, ${m.transitions} transitions${E.replay ? version : ', current: ' + m.current}` : '';
      if (E.replay && E.replay.state) highlightState(E.replay.state.state_index);
    },
    tutorial(m) { showTutorial(m.state); },
    hint(m) { E.hint = m; const el = document.getElementById('hint'); el.textContent = `Hint ${m.hints} (${m.kind.replace(/_/g, ' ')}): ${m.answer}`; keepInView(el); },
    scoring() { const el = document.getElementById('score'); el.textContent = 'running the program on the test schedule…'; keepInView(el); },
    score(m) { E.score = m.result; showScore(m.result); },
    pong(m) { E.rtt = performance.now() - m.t; },
  };

  // ---------------------------------------------------------------- replay of a recorded run
  // (`ersa replay DIR`): a slider over the recording, play/pause and speed; the state the program
  // was in is highlighted in the diagram. Nothing is guided: every page only watches.
  let sliderHeld = false;
  function startReplay(r) {
    E.replay = { info: r, state: null, shownEvents: 0 };
    document.getElementById('feedback').innerHTML = '';
    for (const id of ['buttons-panel', 'tutorial-panel', 'score-panel']) document.getElementById(id).hidden = true;
    document.getElementById('replay-panel').hidden = false;
    document.getElementById('help').textContent = 'Replay: drag the slider or press space to play/pause · mouse: orbit (left), pan (right), zoom (wheel)';
    document.getElementById('replay-dir').textContent = r.dir;
    const slider = document.getElementById('replay-slider');
    slider.max = r.duration;
    const marks = document.getElementById('replay-marks');
    marks.innerHTML = '';
    for (const st of r.steps) { const o = document.createElement('option'); o.value = st.t; marks.appendChild(o); }
    slider.addEventListener('pointerdown', () => { sliderHeld = true; });
    slider.addEventListener('pointerup', () => { sliderHeld = false; });
    slider.addEventListener('input', () => send({ type: 'seek', t: parseFloat(slider.value) }));
    const speed = document.getElementById('replay-speed');
    const play = document.getElementById('replay-play');
    play.addEventListener('click', () => togglePlay());
    speed.addEventListener('change', () => { if (E.replay.state && E.replay.state.playing) send({ type: 'play', playing: true, speed: parseFloat(speed.value) }); });
    window.addEventListener('keydown', ev => { if (ev.key === ' ' && E.replay) { ev.preventDefault(); togglePlay(); } });
  }
  function togglePlay() {
    const playing = !(E.replay.state && E.replay.state.playing);
    send({ type: 'play', playing, speed: parseFloat(document.getElementById('replay-speed').value) });
  }
  function highlightState(index) {
    const dia = document.getElementById('diagram');
    for (const el of dia.querySelectorAll('.replay-current')) { el.classList.remove('replay-current'); el.setAttribute('fill', el.dataset.fill || 'none'); }
    for (const g of dia.querySelectorAll('g.node')) {
      const t = g.querySelector('title');
      if (!t || t.textContent !== 's' + index) continue;
      for (const shape of g.querySelectorAll('ellipse, polygon')) {
        shape.dataset.fill = shape.getAttribute('fill') || 'none';
        shape.setAttribute('fill', '#ffd54f');
        shape.classList.add('replay-current');
      }
      // Keep it in sight in a long program.
      const r = g.getBoundingClientRect(), c = dia.getBoundingClientRect();
      if (r.top < c.top || r.bottom > c.bottom || r.left < c.left || r.right > c.right) centreDiagramOn(g);
    }
  }
  function showReplayState(r) {
    const prev = E.replay.state;
    E.replay.state = r;
    const slider = document.getElementById('replay-slider');
    if (!sliderHeld) slider.value = r.t;
    document.getElementById('replay-play').textContent = r.playing ? '❚❚' : '▶';
    const what = E.replay.info.kind === 'session' ? 'change of state' : 'transition';
    setText(document.getElementById('replay-time'), `t = ${r.t.toFixed(2)} of ${r.duration.toFixed(1)} s · state ${r.state}` +
            (r.undone_later ? ' (undone later)' : '') +
            (r.step >= 0 ? ` · after ${what} ${r.step + 1} of ${E.replay.info.steps.length}` : ` · before the first ${what}`));
    setStatus(`replay · t = ${r.t.toFixed(1)} s · ${r.playing ? 'playing' : 'paused'}`);
    if (!prev || prev.state_index !== r.state_index || prev.state !== r.state) highlightState(r.state_index);
    // A session's feedback up to the slider's time (appended going forward, rebuilt going back).
    const ev = E.replay.info.events || [];
    let n = 0;
    while (n < ev.length && ev[n].t <= r.t + 1e-9) ++n;
    if (n !== E.replay.shownEvents) {
      if (n < E.replay.shownEvents) { document.getElementById('feedback').innerHTML = ''; E.replay.shownEvents = 0; }
      for (let k = E.replay.shownEvents; k < n; ++k) addFeedback(ev[k].kind, '', `${ev[k].t.toFixed(1)} s ${ev[k].message}`);
      E.replay.shownEvents = n;
    }
  }

  // ---------------------------------------------------------------- the program diagram
  // Zoom (wheel, + − fit) and pan (drag) inside #diagram. A new diagram keeps the zoom the user
  // chose; by default it is "readable": the whole program when its labels are at least
  // READABLE_PX high at that size, else labels of that size with the current state in the middle
  // (its neighbourhood in view).
  const READABLE_PX = 12;
  const diaEl = document.getElementById('diagram');
  let diaZoom = null;  // null: automatic (readable), else the user's zoom (1 = Graphviz's size)
  function diaSvg() { return diaEl.querySelector('svg'); }
  function diaNatural(svg) {
    const vb = svg.viewBox && svg.viewBox.baseVal;
    if (vb && vb.width > 0) return { w: vb.width, h: vb.height };
    return { w: parseFloat(svg.getAttribute('width')) || 100, h: parseFloat(svg.getAttribute('height')) || 100 };
  }
  function diaFontUnits(svg) {
    const t = svg.querySelector('g.node text');
    return t ? parseFloat(t.getAttribute('font-size')) || 14 : 14;
  }
  function diaFit(svg) {
    const n = diaNatural(svg);
    return Math.min((diaEl.clientWidth - 4) / n.w, (diaEl.clientHeight - 4) / n.h);
  }
  function diaAutoZoom(svg) {
    const fit = diaFit(svg), readable = READABLE_PX / diaFontUnits(svg);
    return fit * diaFontUnits(svg) >= READABLE_PX ? Math.min(fit, 1.5) : readable;
  }
  function setDiaZoom(z, about) {
    const svg = diaSvg();
    if (!svg) return;
    const n = diaNatural(svg);
    const old = svg.getBoundingClientRect(), c = diaEl.getBoundingClientRect();
    // The point under `about` (client coordinates; default: the middle) stays put.
    const ax = about ? about.x : c.left + c.width / 2, ay = about ? about.y : c.top + c.height / 2;
    const fx = old.width ? (ax - old.left) / old.width : 0.5, fy = old.height ? (ay - old.top) / old.height : 0.5;
    svg.setAttribute('width', (n.w * z).toFixed(1) + 'px');
    svg.setAttribute('height', (n.h * z).toFixed(1) + 'px');
    svg.style.width = svg.style.height = '';
    const now = svg.getBoundingClientRect();
    diaEl.scrollLeft += now.left + fx * now.width - ax;
    diaEl.scrollTop += now.top + fy * now.height - ay;
    E.diagramZoom = z;
  }
  function currentNode() {
    const cur = diaEl.querySelector('[fill="#ffd54f"]');
    return cur ? cur.closest('g.node') || cur : null;
  }
  function centreDiagramOn(el) {
    const r = el.getBoundingClientRect(), c = diaEl.getBoundingClientRect();
    diaEl.scrollLeft += r.left + r.width / 2 - (c.left + c.width / 2);
    diaEl.scrollTop += r.top + r.height / 2 - (c.top + c.height / 2);
  }
  function diagramShown() {
    const svg = diaSvg();
    if (!svg) return;
    svg.removeAttribute('style');
    setDiaZoom(diaZoom === null ? diaAutoZoom(svg) : diaZoom);
    const cur = currentNode();
    if (cur) centreDiagramOn(cur);
  }
  diaEl.addEventListener('wheel', ev => {
    const svg = diaSvg();
    if (!svg) return;
    ev.preventDefault();
    const z = Math.max(0.1, Math.min(4, (E.diagramZoom || 1) * Math.exp(-ev.deltaY * 0.0015)));
    diaZoom = z;
    setDiaZoom(z, { x: ev.clientX, y: ev.clientY });
  }, { passive: false });
  let diaPan = null;
  diaEl.addEventListener('mousedown', ev => {
    if (ev.button !== 0) return;
    diaPan = { x: ev.clientX, y: ev.clientY, l: diaEl.scrollLeft, t: diaEl.scrollTop };
    diaEl.classList.add('panning');
    ev.preventDefault();
  });
  document.addEventListener('mousemove', ev => {
    if (!diaPan) return;
    diaEl.scrollLeft = diaPan.l - (ev.clientX - diaPan.x);
    diaEl.scrollTop = diaPan.t - (ev.clientY - diaPan.y);
  });
  document.addEventListener('mouseup', () => { if (diaPan) { diaPan = null; diaEl.classList.remove('panning'); } });
  document.getElementById('dia-in').onclick = () => { diaZoom = Math.min(4, (E.diagramZoom || 1) * 1.25); setDiaZoom(diaZoom); };
  document.getElementById('dia-out').onclick = () => { diaZoom = Math.max(0.1, (E.diagramZoom || 1) / 1.25); setDiaZoom(diaZoom); };
  document.getElementById('dia-fit').onclick = () => { const svg = diaSvg(); if (svg) { diaZoom = diaFit(svg); setDiaZoom(diaZoom); } };
  document.getElementById('dia-here').onclick = () => { diaZoom = null; diagramShown(); };
  // Tests: the current state's label on the screen (its height in CSS pixels, whether in view).
  E.diagramCurrent = () => {
    const g = currentNode();
    if (!g) return null;
    const t = (g.querySelector ? g.querySelector('text') : null) || g;
    const r = t.getBoundingClientRect(), c = diaEl.getBoundingClientRect();
    return { label: t.textContent, height: r.height, inView: r.left >= c.left - 1 && r.right <= c.right + 1 && r.top >= c.top - 1 && r.bottom <= c.bottom + 1 };
  };

  function addFeedback(kind, code, message) {
    const li = document.createElement('li');
    li.className = kind;
    // The kind as a prefix, unless the message already begins with it ("gesture: pin up").
    li.textContent = message.startsWith(kind + ':') ? message : `${kind}: ${message}`;
    const ol = document.getElementById('feedback');
    ol.appendChild(li);
    ol.scrollTop = ol.scrollHeight;
    keepInView(li);
  }
  // What just arrived (the newest feedback, a hint, the score) must be seen without scrolling: the
  // layout keeps the side panel within the window; if a long answer still pushes it out, the
  // panel scrolls to it.
  function keepInView(el) {
    const side = document.getElementById('side');
    const r = el.getBoundingClientRect(), c = side.getBoundingClientRect();
    if (r.bottom > c.bottom || r.top < c.top) el.scrollIntoView({ block: 'nearest' });
  }

  function showTutorial(t) {
    E.tutorial = t;
    const el = document.getElementById('tutorial');
    if (!t) { el.textContent = 'no tutorial'; return; }
    if (t.finished) { el.innerHTML = '<span class="done">Tutorial complete: now teach the task (dip or place).</span>'; return; }
    if (!t.active) { el.innerHTML = `<em>${t.title}: press start (${t.steps.length} steps).</em>`; return; }
    const s = t.steps[t.step];
    el.innerHTML = '';
    const h = document.createElement('b');
    h.textContent = `Step ${t.step + 1}/${t.steps.length}: ${s.title}`;
    const p = document.createElement('div');
    p.textContent = s.text;
    el.append(h, p);
    if (t.passed > 0) { const d = document.createElement('div'); d.className = 'done'; d.textContent = `${t.passed} passed`; el.append(d); }
  }

  function showScore(r) {
    const el = document.getElementById('score');
    if (r.error) { el.textContent = 'score failed: ' + r.error; return; }
    // Two columns of objects: a whole test schedule fits beside the hint at 1280x800.
    const esc = t => String(t).replace(/[&<>]/g, c => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]);
    const rows = (r.objects || []).map((o, i) => `<span class="${o.outcome === 'correct' ? '' : 'bad'}">${esc(o.arrival ?? i + 1)}. ${esc(o.class ?? '')}: ${esc(o.outcome ?? '')}</span>`).join('');
    el.innerHTML = `<div id="score-line"><b>${r.objects_correct} of ${r.objects_total}</b> objects correct · PAC-U-style level <b>${r.pacu.level}</b> of 5 (${esc(r.pacu.program)}, ${r.pacu.hints} hints; the project's own rubric)</div>` +
      `<div>the run ended: ${esc(r.end_message || r.end_reason)}</div><div class="objects">${rows}</div>`;
    keepInView(el);
  }

  // ---------------------------------------------------------------- gestures in place of buttons
  // hello.gestures: the keypad commands this interface gives by gesture (system.interface); each
  // gets a reminder beside the paper's five, and its button is not on the keypad.
  const GESTURE_LOOK = { point: '∠', lift_twice: '⤒⤒', tap_twice: '⤓⤓', wiggle: '↻↺↻' };
  function addGestureReminders(list) {
    const el = document.getElementById('reminders');
    for (const old of el.querySelectorAll('.interface-gesture')) old.remove();
    E.gestures = list;
    for (const g of list) {
      const span = document.createElement('span');
      span.className = 'interface-gesture';
      span.dataset.gesture = g.gesture;
      span.title = g.spoken + ': ' + g.command.replace(/_/g, ' ') + ' (instead of the ' + g.button + ' button)';
      span.textContent = (GESTURE_LOOK[g.gesture] || '') + ' ' + g.spoken + ' = ' + g.button.toLowerCase();
      el.appendChild(span);
    }
  }

  // ---------------------------------------------------------------- buttons
  const bdiv = document.getElementById('buttons');
  function buildKeypad(commandButtons) {
    const names = [...commandButtons, ...PAGE_ACTIONS];
    const used = new Set(names.map(n => BUTTON_LOOK[n] && BUTTON_LOOK[n].key).filter(Boolean));
    let spare = 0;
    const nextKey = () => { while (used.has(String(++spare)) && spare < 9); used.add(String(spare)); return spare <= 9 ? String(spare) : ''; };
    // Drawn in the keys' order, so the keypad reads 1 2 3 … whatever order the server lists.
    BUTTONS = names.map(name => Object.assign({ name, icon: '' }, BUTTON_LOOK[name] || { key: nextKey() }))
      .sort((a, b) => (a.key || 'z').localeCompare(b.key || 'z'));
    bdiv.replaceChildren();
    for (const b of BUTTONS) {
      const el = document.createElement('button');
      el.id = 'btn-' + b.name;
      el.title = b.label || b.name;
      el.innerHTML = `<span class="icon">${b.icon}</span>${b.short || b.label || b.name} <span class="key">${b.key}</span>`;
      el.addEventListener('click', () => pressButton(b.name));
      bdiv.appendChild(el);
    }
  }
  function pressButton(name) {
    const el = document.getElementById('btn-' + name);
    if (el) {
      el.classList.add('pressed');
      setTimeout(() => el.classList.remove('pressed'), 200);
    }
    if (grab) endGrab();
    if (name === 'HINT') return send({ type: 'hint' });
    if (name === 'SCORE') return send({ type: 'score' });
    send({ type: 'button', button: name });
  }
  document.getElementById('tutorial-start').onclick = () => send({ type: 'tutorial', action: 'start' });
  document.getElementById('tutorial-skip').onclick = () => send({ type: 'tutorial', action: 'skip' });

  // ---------------------------------------------------------------- guiding with the mouse
  const raycaster = new THREE.Raycaster();
  let grab = null;  // {h0: grabbed point, g: current hand point, twist, lastSend}
  function ray(ev) {
    const r = renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    return raycaster.ray;
  }
  function pickGripper(ev) {
    if (!E.state) return null;
    ray(ev);
    const hits = raycaster.intersectObjects(objects.filter(o => o && o.userData.robot));
    const tcp = new THREE.Vector3(...E.state.tcp);
    for (const h of hits) if (h.point.distanceTo(tcp) < GRAB_RADIUS) return h.point.clone();
    return null;
  }
  function sendDrag(force) {
    const now = performance.now();
    if (!force && now - grab.lastSend < 10) return;
    grab.lastSend = now;
    const o = grab.g.clone().sub(grab.h0);
    const d = { type: 'drag', offset: [o.x, o.y, o.z], twist: grab.twist };
    if (grab.tilt) d.tilt = grab.tilt;
    send(d);
  }
  function beginMotionTimer(ev) {
    if (!pendingMotion && E.state && !grab.moved) { pendingMotion = { t0: ev.timeStamp || performance.now(), th: performance.now(), tcp: E.state.tcp.slice() }; grab.moved = true; }
  }
  function endGrab() {
    send({ type: 'release' });
    grab = null;
    E.grabbed = false;
    marker.visible = false;
    if (orbit) orbit.enabled = true;
  }
  renderer.domElement.addEventListener('mousedown', ev => {
    if (ev.button !== 0 || E.role !== 'hand') return;
    const p = pickGripper(ev);
    if (!p) return;
    ev.stopImmediatePropagation();
    ev.preventDefault();
    if (orbit) orbit.enabled = false;
    grab = { h0: p.clone(), g: p.clone(), twist: 0, tilt: 0, tiltGoal: 0, lastSend: 0, moved: false };
    E.grabbed = true;
    marker.position.copy(p);
    marker.visible = true;
    send({ type: 'grab', point: [p.x, p.y, p.z] });
  });
  // pointerrawupdate (Chromium, secure contexts such as localhost) is dispatched as the input
  // arrives; mousemove is aligned to animation frames, which a software-GL browser draws slowly,
  // and that wait was most of the input-to-motion latency. Either way the same handler.
  const MOVE_EVENT = 'onpointerrawupdate' in window ? 'pointerrawupdate' : 'mousemove';
  E.moveEvent = MOVE_EVENT;
  document.addEventListener(MOVE_EVENT, ev => {
    if (!grab) return;
    const r = ray(ev);
    if (ev.shiftKey) {
      // Vertical: a plane through the hand point containing world z, facing the camera.
      const n = new THREE.Vector3().subVectors(camera.position, grab.g); n.z = 0;
      if (n.lengthSq() < 1e-9) return;
      n.normalize();
      const hit = r.intersectPlane(new THREE.Plane().setFromNormalAndCoplanarPoint(n, grab.g), new THREE.Vector3());
      if (!hit) return;
      grab.g.z = hit.z;
    } else {
      const hit = r.intersectPlane(new THREE.Plane(new THREE.Vector3(0, 0, 1), -grab.g.z), new THREE.Vector3());
      if (!hit) return;
      grab.g.x = hit.x; grab.g.y = hit.y;
    }
    // Keep the hand within reach of the grabbed point (the server caps the force as well).
    const o = grab.g.clone().sub(grab.h0);
    if (o.length() > 0.9) grab.g.copy(grab.h0).add(o.setLength(0.9));
    marker.position.copy(grab.g);
    dirty = true;
    beginMotionTimer(ev);
    sendDrag(!pendingMotion || pendingMotion.seq === undefined);
    if (pendingMotion && pendingMotion.seq === undefined) pendingMotion.seq = seq;
  });
  document.addEventListener('mouseup', ev => { if (grab && ev.button === 0) { sendDrag(true); endGrab(); } });
  renderer.domElement.addEventListener('wheel', ev => {
    if (!grab) return;
    ev.stopImmediatePropagation();
    ev.preventDefault();
    grab.twist = Math.max(-TWIST_MAX, Math.min(TWIST_MAX, grab.twist + ev.deltaY * TWIST_PER_WHEEL));
    sendDrag(true);
  }, { passive: false });
  document.getElementById('pip-toggle').onclick = () => setPip(PIP_MODES[(PIP_MODES.indexOf(pipMode) + 1) % PIP_MODES.length]);
  document.getElementById('wrist-toggle').onclick = () => setWristLarge(!wristLarge);
  document.addEventListener('keydown', ev => {
    if (ev.target && ev.target.tagName === 'INPUT') return;
    if (!grab && (ev.key === 'v' || ev.key === 'V')) { setPip(PIP_MODES[(PIP_MODES.indexOf(pipMode) + 1) % PIP_MODES.length]); return; }
    if (!grab && (ev.key === 'w' || ev.key === 'W')) { setWristLarge(!wristLarge); return; }
    const b = BUTTONS.find(b => b.key === ev.key);
    if (b) { pressButton(b.name); ev.preventDefault(); return; }
    // R held: the gripper nods (the point gesture, where the interface uses it).
    if (grab && (ev.key === 'r' || ev.key === 'R')) {
      tiltTo(TILT_NOD);
      ev.preventDefault();
      return;
    }
    if (grab && (ev.key === 'q' || ev.key === 'Q' || ev.key === 'e' || ev.key === 'E')) {
      const s = (ev.key === 'e' || ev.key === 'E') ? 1 : -1;
      grab.twist = Math.max(-TWIST_MAX, Math.min(TWIST_MAX, grab.twist + s * TWIST_PER_KEY));
      sendDrag(true);
    }
  });

  document.addEventListener('keyup', ev => {
    if (grab && (ev.key === 'r' || ev.key === 'R')) tiltTo(0);
  });
  // The nod ramps to its goal at TILT_NOD per TILT_RAMP_S, a drag message every 20 ms.
  let tiltTimer = null;
  function tiltTo(goal) {
    if (!grab) return;
    grab.tiltGoal = goal;
    if (tiltTimer) return;
    tiltTimer = setInterval(() => {
      if (!grab) { clearInterval(tiltTimer); tiltTimer = null; return; }
      const step = TILT_NOD / TILT_RAMP_S * 0.02, d = grab.tiltGoal - grab.tilt;
      grab.tilt = Math.abs(d) <= step ? grab.tiltGoal : grab.tilt + Math.sign(d) * step;
      sendDrag(true);
      if (grab.tilt === grab.tiltGoal) { clearInterval(tiltTimer); tiltTimer = null; }
    }, 20);
  }

  const orbit = new THREE.OrbitControls(camera, renderer.domElement);
  orbit.target.set(0.35, 0.0, 0.25);
  orbit.enableDamping = false;
  orbit.addEventListener('change', () => { dirty = true; });
  orbit.update();  // created after the grab listeners, so a press on the gripper never orbits

  // Test helpers: where on the screen the gripper is (CSS pixels), and the camera.
  E.screenOf = function (p) {
    const v = new THREE.Vector3(p[0], p[1], p[2]).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  };
  E.grabPoint = () => grab && grab.h0.toArray();
  // The objects' drawables (after the static cell and the robot): centre and colour.
  E.objects = () => E.state ? E.state.d.slice(staticCount + robotCount).map(e => ({ p: [e[1], e[2], e[3]], rgba: e.slice(11, 15) })) : [];
  E.gripperScreen = function () {
    // A point on the gripper housing: halfway between the TCP and the grip point, then the nearest robot hit.
    const s = E.state;
    const p = [0, 1, 2].map(i => 0.5 * (s.tcp[i] + s.grip[i]));
    return E.screenOf(p);
  };

  function frame() {
    requestAnimationFrame(frame);
    if (!dirty) return;  // draw only when something changed (a software-GL browser needs the CPU less)
    dirty = false;
    const t0 = performance.now();
    renderer.autoClear = true;
    renderer.render(scene, camera);
    renderer.autoClear = false;
    if (pipMode !== 'off') {
      const w = view.clientWidth, h = view.clientHeight;
      const x = w - PIP_W - MARGIN, y = h - PIP_H - 36;  // below the warning line
      placePipCamera();
      renderer.setScissorTest(true);
      renderer.setScissor(x - 2, y - 2, PIP_W + 4, PIP_H + 4);
      renderer.setViewport(x - 2, y - 2, PIP_W + 4, PIP_H + 4);
      renderer.setClearColor(0x445566);
      renderer.clear();
      renderer.setScissor(x, y, PIP_W, PIP_H);
      renderer.setViewport(x, y, PIP_W, PIP_H);
      renderer.setClearColor(0xd8dde2);
      renderer.clear();
      renderer.render(scene, pipCamera);
      renderer.setScissorTest(false);
      renderer.setViewport(0, 0, w, h);
      renderer.setClearColor(0xb8c4d0);
      E.pipRect = { left: x, top: h - y - PIP_H, width: PIP_W, height: PIP_H };
    }
    renderer.clearDepth();
    renderer.render(hud, hudCamera);
    const ms = performance.now() - t0;
    E.renderMs = E.renderMs === undefined ? ms : 0.9 * E.renderMs + 0.1 * ms;
  }
  setPip(pipMode);
  resize();
  connect();
  requestAnimationFrame(frame);
})();
