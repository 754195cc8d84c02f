// What a first-time trainee sees, at 1280x800 and at 1920x1080: after a Hint and after Score,
// the answer, the newest feedback line and the score are inside the viewport without scrolling
// (checked from the page's layout: inside the window, inside every clipping ancestor, and the
// element itself at its centre; screenshots kept in WORK); the height readout matches the TCP's
// height (the state's, which is the server's) within 1 mm; a too-small pin (6 mm in 0.65 s) is
// answered with a near-miss message; the second view and the larger wrist image switch. Every
// message the page received is checked against the schema. Same arguments as browser_dip_test.mjs.
import fs from 'node:fs';
import path from 'node:path';
import { checkPageMessages, launchChromium, line, makeChecker, moveThrough, parseArgs, sleep, startServer,
         watchPageMessages } from './browser_support.mjs';

const args = parseArgs('browser_view_test', ['ersa', 'node-modules', 'chromium', 'scenario', 'schema', 'work']);
const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const checker = makeChecker();
const check = checker.check;

const server = await startServer('browser_view_test', args.ersa, args.scenario, path.join(work, 'session'));
const browser = await launchChromium(args['node-modules'], args.chromium);
const context = browser.context;
const messages = watchPageMessages(context, args.schema);
try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(server.url);
  await page.waitForFunction(() => window.ersa && window.ersa.ready && window.ersa.stateCount > 5, null, { timeout: 60000 });
  const E = (f, a) => page.evaluate(f, a);

  // Whether the element is fully seen: inside the window, inside each ancestor that clips
  // (overflow not visible), and on top at its centre (nothing covers it).
  const inView = sel => E(sel => {
    const el = typeof sel === 'string' ? document.querySelector(sel) : null;
    if (!el) return { ok: false, why: 'no element' };
    const r = el.getBoundingClientRect();
    if (r.width < 1 || r.height < 1) return { ok: false, why: 'empty' };
    const W = window.innerWidth, H = window.innerHeight;
    if (r.left < -0.5 || r.top < -0.5 || r.right > W + 0.5 || r.bottom > H + 0.5)
      return { ok: false, why: `outside the window: ${r.top.toFixed(0)}..${r.bottom.toFixed(0)} of ${H}` };
    for (let a = el.parentElement; a; a = a.parentElement) {
      const st = getComputedStyle(a);
      if (st.overflowX === 'visible' && st.overflowY === 'visible') continue;
      const c = a.getBoundingClientRect();
      if (r.top < c.top - 0.5 || r.bottom > c.bottom + 0.5 || r.left < c.left - 0.5 || r.right > c.right + 0.5)
        return { ok: false, why: `clipped by #${a.id || a.tagName}: ${r.top.toFixed(0)}..${r.bottom.toFixed(0)} in ${c.top.toFixed(0)}..${c.bottom.toFixed(0)}` };
    }
    const hit = document.elementFromPoint((r.left + r.right) / 2, (r.top + Math.min(r.bottom, r.top + 12)) / 2);
    if (!hit || !(hit === el || el.contains(hit))) return { ok: false, why: `covered by ${hit && (hit.id || hit.tagName)}` };
    return { ok: true, why: `${r.top.toFixed(0)}..${r.bottom.toFixed(0)} of ${H}` };
  }, sel);
  const sideScrolled = () => E(() => document.getElementById('side').scrollTop);

  // ---------------------------------------------------------------- grab, height readout, small pin
  const s = await E(() => window.ersa.gripperScreen());
  await page.mouse.move(s.x, s.y);
  await page.mouse.down();
  await sleep(100);
  const h0 = await E(() => window.ersa.grabPoint());
  check(!!h0, 'the press grabbed the gripper');
  await sleep(1500);  // standstill
  // The readout at rest against the TCP's height in the state message (world z: the table top is z = 0).
  const depth = await E(() => ({ d: window.ersa.depth, tcp: window.ersa.state.tcp, text: document.getElementById('depth').textContent }));
  const shown = parseFloat((depth.text.match(/TCP ([0-9.]+) cm above the table/) || [])[1]);
  check(Math.abs(shown / 100 - depth.tcp[2]) <= 0.001, `the height readout (${depth.text}) matches the TCP's height ${(depth.tcp[2] * 100).toFixed(2)} cm within 1 mm`);
  // A pin of 6 mm in 0.65 s: too small to count, answered as a near miss.
  const n0 = await E(() => window.ersa.feedback.length);
  await page.keyboard.down('Shift');
  await moveThrough(page, line(h0, [h0[0], h0[1], h0[2] - 0.006], 10).concat(line([h0[0], h0[1], h0[2] - 0.006], h0, 10)), 650);
  await page.keyboard.up('Shift');
  let near = null;
  for (let t = 0; t < 8000 && !near; t += 200) {
    near = await E(n => window.ersa.feedback.slice(n).find(f => f.kind === 'gesture'), n0);
    if (!near) await sleep(200);
  }
  check(near && near.data.verdict === 'rejected' && /^almost a pin down: .*depth [0-9.]+ mm below minimum/.test(near.message),
        `a too-small pin is answered with a near-miss message (${near ? near.message : 'nothing heard'})`);
  const lastLine = await E(() => { const li = document.querySelectorAll('#feedback li'); return li.length ? li[li.length - 1].textContent : ''; });
  check(!/gesture: gesture:/.test(await page.textContent('#feedback')), `no feedback line says "gesture:" twice (${lastLine})`);
  await page.mouse.up();
  await sleep(500);

  // Feedback enough to overflow the list: buttons that are refused or warn.
  for (const k of ['4', '5', '5', '9', '4', '5']) { await page.keyboard.press(k); await sleep(250); }

  // ---------------------------------------------------------------- at both sizes
  for (const [w, h] of [[1280, 800], [1920, 1080]]) {
    await page.setViewportSize({ width: w, height: h });
    await sleep(500);
    const hints = await E(() => (window.ersa.hint ? window.ersa.hint.hints : 0));
    await page.keyboard.press('7');
    await page.waitForFunction(n => window.ersa.hint && window.ersa.hint.hints > n, hints, { timeout: 10000 });
    await sleep(300);
    for (const [what, sel] of [['the hint\'s answer', '#hint'], ['the newest feedback line', '#feedback li:last-child']]) {
      const v = await inView(sel);
      check(v.ok, `${w}x${h}, after Hint: ${what} is in the viewport (${v.why})`);
    }
    check(await sideScrolled() === 0, `${w}x${h}: the side panel was not scrolled to show them`);
    await page.screenshot({ path: path.join(work, `hint_${w}x${h}.png`) });

    const scoresBefore = messages.counts.score || 0;
    await page.keyboard.press('8');
    await page.waitForFunction(() => document.getElementById('score').textContent.length > 0, null, { timeout: 30000 });
    for (let t = 0; t < 600000 && (messages.counts.score || 0) === scoresBefore; t += 250) await sleep(250);
    await page.waitForFunction(() => document.getElementById('score-line'), null, { timeout: 30000 });
    await sleep(300);
    for (const [what, sel] of [['the score', '#score-line'], ['the whole score', '#score'], ['the hint\'s answer', '#hint'],
                               ['the newest feedback line', '#feedback li:last-child']]) {
      const v = await inView(sel);
      check(v.ok, `${w}x${h}, after Score: ${what} is in the viewport (${v.why})`);
    }
    check(await sideScrolled() === 0, `${w}x${h}: the side panel was not scrolled to show the score`);
    await page.screenshot({ path: path.join(work, `score_${w}x${h}.png`) });
  }

  // ---------------------------------------------------------------- second view, larger wrist image
  check(await E(() => window.ersa.pip) === 'side', 'the second view is on by default (side)');
  await page.keyboard.press('v');
  check(await E(() => window.ersa.pip) === 'top', 'V switches it to the top view');
  await page.keyboard.press('w');
  const wr = await E(() => window.ersa.wristRect);
  check(wr && wr.w >= 480, `W shows the wrist image larger (${wr && wr.w.toFixed(0)} px wide)`);
  await sleep(500);
  await page.screenshot({ path: path.join(work, 'top_view_large_wrist.png') });
  await page.keyboard.press('v');
  check(await E(() => window.ersa.pip) === 'off', 'V again: no second view');
  await page.keyboard.press('w');
  check(await E(() => window.ersa.wristRect.w) === 240, 'W again: the wrist image at its size');
} catch (e) {
  console.error('browser_view_test: ' + (e && e.stack || e));
  checker.failures++;
} finally {
  await browser.close();
}
await server.stop();
fs.writeFileSync(path.join(work, 'server.log'), server.log.join('\n') + '\n');
checkPageMessages(messages, check, args.schema, work, ['hello', 'scene', 'state', 'program', 'feedback', 'hint', 'scoring', 'score']);
console.log(checker.failures ? `browser_view_test: ${checker.failures} check(s) failed` : 'browser_view_test: all checks passed');
process.exit(checker.failures ? 1 : 0);
