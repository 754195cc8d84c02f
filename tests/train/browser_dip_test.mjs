// A scripted trainee teaches the whole dip-or-place task through the page, with only the mouse,
// Shift, the wheel and the keys: the mouse guides the gripper to each place of the teaching plan
// (scenarios/dip_or_place.plan.yaml), makes the gesture or presses the button of each step. First
// the dip case; RUN then stops at the observation pose with a cube, and the place case is taught
// there, with the loop over the crosses (a circle back to the cross check) and the free cross.
// After the circle the researcher's hint must say where the next step is (back over the next
// cross, then BRANCH). The program must have the task's structure (27 transitions) and `ersa
// program` must replay the written session into the same program. Score runs it on the test
// schedule: every object correct (8 of 8); the page says it is scoring while the run lasts. The
// height readout above the object matches the TCP's height above the object's top within 1 mm.
// Every message the page received is checked against docs/schemas/page-messages.schema.json.
// Same arguments as browser_test.mjs (no golden).
import fs from 'node:fs';
import path from 'node:path';
import { checkPageMessages, circlePoints, launchChromium, line, makeChecker, moveThrough as moveThroughOn, parseArgs, replaySession,
         sleep, startServer, watchPageMessages } from './browser_support.mjs';

const args = parseArgs('browser_dip_test', ['ersa', 'node-modules', 'chromium', 'scenario', 'schema', 'work']);
const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const out = path.join(work, 'session');
const checker = makeChecker();
const check = checker.check;

const server = await startServer('browser_dip_test', args.ersa, args.scenario, out);
const serverLog = server.log;
const browser = await launchChromium(args['node-modules'], args.chromium);
const context = browser.context;
const messages = watchPageMessages(context, args.schema);
let program = null;
try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(server.url);
  await page.waitForFunction(() => window.ersa && window.ersa.ready && window.ersa.stateCount > 5, null, { timeout: 60000 });
  const E = (f, a) => page.evaluate(f, a);
  const tcp = () => E(() => window.ersa.state.tcp);
  const fbCount = () => E(() => window.ersa.feedback.length);
  const newFeedback = from => E(n => window.ersa.feedback.slice(n).map(f => `${f.kind}:${f.code}`), from);

  const moveThrough = (points, ms) => moveThroughOn(page, points, ms);
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

  // Hold the gripper: hand point h (world), TCP when grabbed.
  let hand = null;
  async function grab() {
    const s = await E(() => window.ersa.gripperScreen());
    await page.mouse.move(s.x, s.y);
    await page.mouse.down();
    await sleep(60);
    const h = await E(() => window.ersa.grabPoint());
    if (!h) throw new Error('the press did not grab the gripper');
    hand = { h0: h, g: h.slice(), tcp0: await tcp() };
  }
  async function release() { await page.mouse.up(); hand = null; await sleep(400); }
  // Guide the TCP to P: horizontally first (at the current height), then vertically with Shift,
  // or the other way round when going up (lift before travelling, as a person does).
  async function guideTo(P) {
    if (!hand) await grab();
    const want = [0, 1, 2].map(i => hand.h0[i] + (P[i] - hand.tcp0[i]));
    const horiz = async () => {
      const to = [want[0], want[1], hand.g[2]];
      const d = dist(hand.g, to);
      if (d > 1e-4) await moveThrough(line(hand.g, to, Math.max(4, Math.ceil(d / 0.01))), Math.max(300, d / 0.12 * 1000));
      hand.g = to;
    };
    const vert = async () => {
      const to = [hand.g[0], hand.g[1], want[2]];
      const d = dist(hand.g, to);
      await page.keyboard.down('Shift');
      if (d > 1e-4) await moveThrough(line(hand.g, to, Math.max(4, Math.ceil(d / 0.01))), Math.max(300, d / 0.10 * 1000));
      await page.keyboard.up('Shift');
      hand.g = to;
    };
    if (want[2] > hand.g[2]) { await vert(); await horiz(); } else { await horiz(); await vert(); }
    await sleep(1500);  // standstill
  }
  async function pin(depth) {  // depth > 0: pin down; < 0: pin up
    const g = hand.g, to = [g[0], g[1], g[2] - depth];
    await page.keyboard.down('Shift');
    await moveThrough(line(g, to, 10).concat(line(to, g, 10)), 650);
    await page.keyboard.up('Shift');
    await sleep(1400);
  }
  async function twist(sign) {
    for (let k = 0; k < 5; ++k) { await page.mouse.wheel(0, sign * 100); await sleep(60); }
    for (let k = 0; k < 5; ++k) { await page.mouse.wheel(0, -sign * 100); await sleep(60); }
    await sleep(1400);
  }
  async function circleAbout(C, r) {  // C: TCP centre; the hand goes to C + (r, 0, 0) first
    await guideTo([C[0] + r, C[1], C[2]]);
    const c = [hand.g[0] - r, hand.g[1], hand.g[2]];
    const pts = circlePoints(c, r);
    await moveThrough(pts, 2600);
    hand.g = pts[pts.length - 1];
    await sleep(1400);
  }
  async function key(k) { if (hand) await release(); await page.keyboard.press(k); await sleep(800); }
  // One plan step: do it, and read back what the programmer said. A gesture the recognizer heard
  // as "almost" one (or not at all: merged into guiding) is made again, as a trainee does after
  // that feedback; on a busy machine the page's mouse events arrive late and a pin can come out
  // too short. A wrong gesture or a refusal is not retried: that is a failure.
  const nearMisses = from => E(n => window.ersa.feedback.slice(n).filter(f => f.kind === 'gesture' && f.data && f.data.verdict !== 'gesture').length, from);
  async function step(label, want, fn, ms = 8000) {
    let got = [];
    for (let attempt = 0; attempt < 3; ++attempt) {
      const n = await fbCount();
      await fn();
      for (let t = 0; t < ms; t += 200) {
        got = await newFeedback(n);
        if (got.some(s => s === want || s.startsWith('refused:'))) break;
        await sleep(200);
      }
      if (got.includes(want) || got.some(s => s.startsWith('refused:') || s.startsWith('applied:'))) break;
      const missed = await nearMisses(n);
      if (missed === 0 && got.some(s => s.startsWith('gesture:'))) break;
      console.log(`note ${label}: ${missed ? 'almost a gesture' : 'nothing heard'} (${got.join(', ')}), doing it again`);
    }
    check(got.includes(want), `${label}: ${want}` + (got.includes(want) ? '' : ` (heard: ${got.join(', ')})`));
  }

  // The dip object in the arrival rectangle.
  let obj = null;
  for (let t = 0; t < 20000 && !obj; t += 250) {
    obj = (await E(() => window.ersa.objects())).find(o => o.rgba[0] > 0.5 && o.rgba[1] < 0.3 && Math.abs(o.p[0] - 0.50) < 0.08 && Math.abs(o.p[1] - 0.05) < 0.06);
    if (!obj) await sleep(250);
  }
  check(!!obj, 'a dip object (red cylinder) lies in the arrival rectangle');
  const O = obj.p;
  const above = dz => [O[0], O[1], O[2] + dz];

  await step('observe', 'applied:absolute_move', async () => { await guideTo([0.50, 0.05, 0.50]); await pin(0.03); });
  await step('branch', 'applied:branch', async () => key('3'));
  await step('dip_above', 'applied:object_relative_move', async () => {
    await guideTo(above(0.105));
    // The height readout: the TCP above the table and above the cylinder's top (6 cm high).
    const d = await E(() => ({ d: window.ersa.depth, tcp: window.ersa.state.tcp }));
    const want = d.tcp[2] - (O[2] + 0.03);
    check(d.d && d.d.object && Math.abs(d.d.below - want) <= 0.001 && Math.abs(d.d.table - d.tcp[2]) <= 0.001,
          `the height readout over the cylinder (${d.d && d.d.text}) matches the TCP: ${(d.tcp[2] * 100).toFixed(1)} cm above the table, ${(want * 100).toFixed(1)} cm above its top`);
    await key('1');
  });
  await step('dip_at', 'applied:relative_move', async () => { await guideTo(above(0.005)); await pin(-0.03); });
  await step('dip_closed', 'applied:gripper', async () => key('2'));
  await step('dip_saved', 'applied:save', async () => { await grab(); await sleep(1200); await twist(+1); });
  await step('dip_lifted', 'applied:relative_move', async () => { await guideTo(above(0.155)); await pin(-0.03); });
  await step('dip_over_container', 'applied:absolute_move', async () => { await guideTo([0.35, 0.40, 0.25]); await pin(0.03); });
  await step('dip_in_container', 'applied:absolute_move', async () => { await guideTo([0.35, 0.40, 0.095]); await pin(0.025); });
  await step('dip_out', 'applied:absolute_move', async () => { await guideTo([0.35, 0.40, 0.25]); await pin(0.03); });
  await step('dip_via', 'applied:absolute_move', async () => { await guideTo([0.50, 0.05, 0.20]); await pin(0.03); });
  await step('dip_restored', 'applied:restore', async () => { await twist(-1); });
  await step('dip_released', 'applied:gripper', async () => key('2'));
  await step('dip_clear', 'applied:relative_move', async () => { await guideTo(above(0.155)); await pin(-0.03); });
  await step('dip_home', 'applied:absolute_move', async () => { await guideTo([0.50, 0.05, 0.50]); await pin(0.03); });
  await step('link to observe', 'applied:link', async () => { await circleAbout([0.50, 0.05, 0.51], 0.05); });
  if (hand) await release();
  // RUN: from the start, the program moves to observe, sees the cube that arrived meanwhile, has
  // no transition for it and comes back to programming there; the view followed the run.
  const statesBefore = await E(() => window.ersa.stateCount);
  await step('RUN', 'run:run', async () => key('6'), 120000);
  check(await E(() => window.ersa.program.current) === 's1', `after RUN the current state is observe (s1): ${await E(() => window.ersa.program.current)}`);
  check(await E(() => window.ersa.stateCount) > statesBefore + 10, 'state messages kept coming during the run');
  program = await E(() => window.ersa.program);
  check(program && program.transitions === 15, `the program has the dip case's 15 transitions (${program && program.transitions})`);
  await page.screenshot({ path: path.join(work, 'dip_taught.png') });

  // ---------------------------------------------------------------- the place case, with the loop
  // The cube that stopped the run lies in the arrival rectangle.
  let cube = null;
  for (let t = 0; t < 20000 && !cube; t += 250) {
    cube = (await E(() => window.ersa.objects())).find(o => o.rgba[2] > 0.5 && o.rgba[0] < 0.3 && Math.abs(o.p[0] - 0.50) < 0.08 && Math.abs(o.p[1] - 0.05) < 0.06);
    if (!cube) await sleep(250);
  }
  check(!!cube, 'a place object (blue cube) lies in the arrival rectangle');
  const C = cube.p;
  const aboveC = dz => [C[0], C[1], C[2] + dz];
  // The crosses of scenarios/dip_or_place.yaml, right to left; heights are above the table top (z = 0).
  const cross = (k, z) => [0.30, -0.30 - 0.10 * k, z];
  await step('place_object', 'applied:branch', async () => key('3'));
  await step('place_above', 'applied:object_relative_move', async () => { await guideTo(aboveC(0.105)); await key('1'); });
  await step('place_at', 'applied:relative_move', async () => { await guideTo(aboveC(0.005)); await pin(-0.03); });
  await step('place_closed', 'applied:gripper', async () => key('2'));
  await step('place_lifted', 'applied:relative_move', async () => { await guideTo(aboveC(0.155)); await pin(-0.03); });
  await step('cross_check', 'applied:absolute_move', async () => { await guideTo(cross(0, 0.24)); await pin(0.03); });
  await step('cross_occupied', 'applied:branch', async () => key('3'));
  await step('cross_next', 'applied:relative_move', async () => { await guideTo(cross(1, 0.24)); await pin(-0.03); });
  await step('link to cross_check', 'applied:link', async () => { await circleAbout(cross(0, 0.25), 0.05); });
  if (hand) await release();
  // The loop step: the researcher says where the next step is (back over the next cross first).
  await page.keyboard.press('7');
  await page.waitForFunction(() => window.ersa.hint, null, { timeout: 10000 });
  const loopHint = await E(() => window.ersa.hint.answer);
  check(/back over the second cross from the right, 24 cm above the table/.test(loopHint) && /BRANCH/.test(loopHint) &&
        loopHint.includes(await E(() => window.ersa.program.current)),
        `after the circle back to the cross check the hint says where: ${loopHint}`);
  await step('cross_free', 'applied:branch', async () => { await guideTo(cross(1, 0.24)); await key('3'); });
  await step('cross_at', 'applied:relative_move', async () => { await guideTo(cross(1, 0.027)); await pin(-0.03); });
  await step('cross_released', 'applied:gripper', async () => key('2'));
  await step('cross_clear', 'applied:relative_move', async () => { await guideTo(cross(1, 0.177)); await pin(-0.03); });
  await step('place_home', 'applied:absolute_move', async () => { await guideTo([0.50, 0.05, 0.50]); await pin(0.03); });
  await step('link to observe (place)', 'applied:link', async () => { await circleAbout([0.50, 0.05, 0.51], 0.05); });
  if (hand) await release();
  program = await E(() => window.ersa.program);
  check(program && program.transitions === 27, `the program has the whole task's 27 transitions (${program && program.transitions})`);
  // The diagram shows the current state's label readably (the diagram zooms to it).
  const cur = await E(() => window.ersa.diagramCurrent());
  check(cur && cur.inView && cur.height >= 10, `the current state's label in the diagram is in view and readable (${cur && JSON.stringify(cur)})`);
  await page.screenshot({ path: path.join(work, 'task_taught.png') });

  // Score: the program on the test schedule, with the hints counted (none asked).
  await page.keyboard.press('8');
  // The page says the score is running (the "scoring" message comes before the run, not with the score).
  const scoringShown = await page.waitForFunction(() => !window.ersa.score && document.getElementById('score').textContent.includes('running the program'),
                                                  null, { timeout: 30000, polling: 50 }).then(() => true, () => false);
  check(scoringShown, 'while Score runs, the page says so');
  await page.waitForFunction(() => window.ersa.score, null, { timeout: 600000 });
  // Sent with the score they would arrive within a millisecond of it; sent first, a run earlier
  // (the whole task's run on the test schedule: seconds).
  const scoringLead = messages.first.score - messages.first.scoring;
  check(scoringLead > 100, `the scoring message came ${scoringLead} ms before the score`);
  const score = await E(() => window.ersa.score);
  check(score && score.pacu && Number.isInteger(score.pacu.level), `Score shows a PAC-U-style level (${score && score.pacu && score.pacu.level}, ${score && score.pacu && score.pacu.program})`);
  check(score && score.objects_total === 8 && score.objects_correct === 8, `the taught program scores ${score && score.objects_correct} of ${score && score.objects_total}`);
  await E(() => { document.getElementById('side').scrollTop = 1e6; });
  await sleep(300);
  await page.screenshot({ path: path.join(work, 'dip_scored.png') });
} catch (e) {
  console.error('browser_dip_test: ' + (e && e.stack || e));
  checker.failures++;
} finally {
  await browser.close();
}
await server.stop();
fs.writeFileSync(path.join(work, 'server.log'), serverLog.join('\n') + '\n');
checkPageMessages(messages, check, args.schema, work, ['hello', 'scene', 'state', 'program', 'feedback', 'released', 'scoring', 'score']);
check(fs.existsSync(path.join(out, 'result.json')), 'result.json written');
const rep = replaySession(args.ersa, out, work);
check(rep.ok, 'ersa program replays the session' + (rep.ok ? '' : ': ' + rep.error));
if (rep.ok) {
  check(rep.live.transitions.length === 27 && rep.live.inputs.length === 3,
        `the written program: ${rep.live.transitions.length} transitions, ${rep.live.inputs.length} input`);
  check(rep.same, `the replayed session gives the same program (largest difference ${rep.maxDiff.toExponential(1)})`);
}
console.log(checker.failures ? `browser_dip_test: ${checker.failures} check(s) failed` : 'browser_dip_test: all checks passed');
process.exit(checker.failures ? 1 : 0);
