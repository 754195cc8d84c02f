// The training page with the gesture interface (system.interface: OBJECT, GRIPPER, BRANCH and
// VARIABLE by gesture; docs/gestures.md "Gestures in place of buttons"): the keypad has only the
// buttons still in use, the reminders show the four gestures, the tutorial's VARIABLE step says
// how to wiggle; a trainee taps twice (branch), wiggles (variable) and nods (point) through the
// page and the programmer recognizes each as its gesture and answers the first two with their command. Every message is checked against the
// schema. Same arguments as browser_view_test.mjs.
import fs from 'node:fs';
import path from 'node:path';
import { checkPageMessages, launchChromium, line, makeChecker, moveThrough, parseArgs, sleep, startServing,
         watchPageMessages } from './browser_support.mjs';

const args = parseArgs('browser_gestures_test', ['ersa', 'node-modules', 'chromium', 'scenario', 'schema', 'work']);
const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const checker = makeChecker();
const check = checker.check;

const server = await startServing('browser_gestures_test', args.ersa, [
  'train', args.scenario, '--port', '0', '--out', path.join(work, 'session'), '--quit-after', '900', '--tutorial',
  '--set', 'system.interface.object=point', '--set', 'system.interface.gripper=lift_twice',
  '--set', 'system.interface.branch=tap_twice', '--set', 'system.interface.variable=wiggle']);
const browser = await launchChromium(args['node-modules'], args.chromium);
const context = browser.context;
const messages = watchPageMessages(context, args.schema);
try {
  const page = context.pages()[0] || await context.newPage();
  await page.goto(server.url);
  await page.waitForFunction(() => window.ersa && window.ersa.ready && window.ersa.stateCount > 5, null, { timeout: 60000 });
  const E = (f, a) => page.evaluate(f, a);

  // ---------------------------------------------------------------- keypad, reminders, tutorial
  const keypad = await E(() => [...document.querySelectorAll('#buttons button')].map(b => b.id.replace('btn-', '')));
  for (const gone of ['OBJECT', 'GRIPPER', 'BRANCH', 'VARIABLE'])
    check(!keypad.includes(gone), `no ${gone} button on the keypad (${keypad.join(' ')})`);
  for (const kept of ['UNDO', 'RUN', 'LOOP', 'HINT']) check(keypad.includes(kept), `the ${kept} button is there`);
  const reminders = await E(() => [...document.querySelectorAll('#reminders .interface-gesture')].map(s => s.textContent));
  for (const want of ['point = object', 'lift twice = gripper', 'tap twice = branch', 'wiggle = variable'])
    check(reminders.some(r => r.includes(want)), `a reminder says "${want}" (${reminders.join(' | ')})`);
  const steps = await E(() => window.ersa.tutorial && window.ersa.tutorial.steps);
  const variable = steps && steps.find(s => s.id === 'variable');
  check(variable && /wiggle/i.test(variable.title) && /back and forth/.test(variable.text),
        `the tutorial's variable step teaches the wiggle (${variable && variable.title})`);

  // ---------------------------------------------------------------- the gestures through the page
  const fbCount = () => E(() => window.ersa.feedback.length);
  const since = n => E(n => window.ersa.feedback.slice(n).map(f => `${f.kind}:${f.code}`), n);
  const waitFor = async (from, want, ms = 8000) => {
    for (let t = 0; t < ms; t += 200) {
      const got = await since(from);
      if (want.every(w => got.includes(w))) return got;
      await sleep(200);
    }
    return since(from);
  };
  const s = await E(() => window.ersa.gripperScreen());
  await page.mouse.move(s.x, s.y);
  await page.mouse.down();
  await sleep(60);
  const h0 = await E(() => window.ersa.grabPoint());
  check(!!h0, 'the gripper is held');
  await sleep(1500);
  // Tap twice: two 3 cm pins down in one motion (Shift + drag down, up, down, up), no rest between.
  let n = await fbCount();
  const low = [h0[0], h0[1], h0[2] - 0.03];
  await page.keyboard.down('Shift');
  await moveThrough(page, line(h0, low, 8).concat(line(low, h0, 8), line(h0, low, 8), line(low, h0, 8)), 1300);
  await page.keyboard.up('Shift');
  let got = await waitFor(n, ['gesture:tap_twice', 'applied:branch']);
  check(got.includes('gesture:tap_twice') && got.includes('applied:branch'), `tap twice is a branch (${got.join(' ')})`);
  // The page released the hand for the branch (the robot perceives): hold it again.
  const held = await E(() => window.ersa.grabbed);
  if (!held) {
    const s2 = await E(() => window.ersa.gripperScreen());
    await page.mouse.up();
    await page.mouse.move(s2.x, s2.y);
    await page.mouse.down();
  }
  await sleep(1500);
  // Wiggle: the wheel turns the last joint there, back past the start, there again, back.
  n = await fbCount();
  for (const [notches, sign] of [[3, 1], [6, -1], [6, 1], [3, -1]])
    for (let k = 0; k < notches; ++k) { await page.mouse.wheel(0, sign * 100); await sleep(50); }
  got = await waitFor(n, ['gesture:wiggle', 'applied:variable']);
  check(got.includes('gesture:wiggle') && got.includes('applied:variable'), `a wiggle selects the variable (${got.join(' ')})`);
  // Nod: R held for a moment. The branch pending saw what the camera saw; the point is heard either way.
  await sleep(1500);
  n = await fbCount();
  await page.keyboard.down('r');
  await sleep(1000);
  await page.keyboard.up('r');
  got = await waitFor(n, ['gesture:point']);
  const heard = await E(n => window.ersa.feedback.slice(n).filter(f => f.code === 'point').map(f => f.message), n);
  check(heard.includes('gesture: point'), `R held then let go is a point, recognized (${heard.join(' | ')})`);
  await page.mouse.up();
  await page.screenshot({ path: path.join(work, 'gesture_interface.png') });
} catch (e) {
  console.error('browser_gestures_test: ' + (e && e.stack || e));
  checker.failures++;
} finally {
  await browser.close();
}
await server.stop();
fs.writeFileSync(path.join(work, 'server.log'), server.log.join('\n') + '\n');
checkPageMessages(messages, check, args.schema, work, ['hello', 'scene', 'state', 'program', 'feedback']);
console.log(checker.failures ? `browser_gestures_test: ${checker.failures} check(s) failed` : 'browser_gestures_test: all checks passed');
process.exit(checker.failures ? 1 : 0);
