// A scripted trainee on the training page (the moves of browser_dip_test.mjs, as functions, for
// tests that teach through the page: tests/lab/browser_lab_test.mjs): it holds the gripper with
// the mouse, guides it to world points, makes pins, twists and circles, presses keys, and checks
// what the programmer answered to each step.
import { circlePoints, line, moveThrough as moveThroughOn, sleep } from './browser_support.mjs';

export function makeTrainee(page, check) {
  const E = (f, a) => page.evaluate(f, a);
  const tcp = () => E(() => window.ersa.state.tcp);
  const fbCount = () => E(() => window.ersa.feedback.length);
  const newFeedback = from => E(n => window.ersa.feedback.slice(n).map(f => `${f.kind}:${f.code}`), from);
  const moveThrough = (points, ms) => moveThroughOn(page, points, ms);
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  const T = { hand: null };
  // Hold the gripper: hand point h (world), TCP when grabbed.
  T.grab = async () => {
    const s = await E(() => window.ersa.gripperScreen());
    await page.mouse.move(s.x, s.y);
    await page.mouse.down();
    await sleep(60);
    const h = await E(() => window.ersa.grabPoint());
    if (!h) throw new Error('the press did not grab the gripper');
    T.hand = { h0: h, g: h.slice(), tcp0: await tcp() };
  };
  T.release = async () => { await page.mouse.up(); T.hand = null; await sleep(400); };
  // Guide the TCP to P: horizontally first, then vertically with Shift (lift first when going up).
  T.guideTo = async P => {
    if (!T.hand) await T.grab();
    const hand = T.hand;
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
  };
  T.pin = async depth => {  // depth > 0: pin down; < 0: pin up
    const g = T.hand.g, to = [g[0], g[1], g[2] - depth];
    await page.keyboard.down('Shift');
    await moveThrough(line(g, to, 10).concat(line(to, g, 10)), 650);
    await page.keyboard.up('Shift');
    await sleep(1400);
  };
  T.twist = async sign => {
    for (let k = 0; k < 5; ++k) { await page.mouse.wheel(0, sign * 100); await sleep(60); }
    for (let k = 0; k < 5; ++k) { await page.mouse.wheel(0, -sign * 100); await sleep(60); }
    await sleep(1400);
  };
  T.circleAbout = async (C, r) => {  // C: TCP centre; the hand goes to C + (r, 0, 0) first
    await T.guideTo([C[0] + r, C[1], C[2]]);
    const c = [T.hand.g[0] - r, T.hand.g[1], T.hand.g[2]];
    const pts = circlePoints(c, r);
    await moveThrough(pts, 2600);
    T.hand.g = pts[pts.length - 1];
    await sleep(1400);
  };
  T.key = async k => { if (T.hand) await T.release(); await page.keyboard.press(k); await sleep(800); };
  // One plan step: do it, and read back what the programmer said; a gesture heard as "almost"
  // one (or not at all) is made again, as a trainee does after that feedback. A wrong gesture or
  // a refusal is not retried: that is a failure.
  const nearMisses = from => E(n => window.ersa.feedback.slice(n).filter(f => f.kind === 'gesture' && f.data && f.data.verdict !== 'gesture').length, from);
  T.step = async (label, want, fn, ms = 8000) => {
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
    return got.includes(want);
  };
  // An object of the cell near (x, y) of the colour test, or null (polls for `ms`).
  T.findObject = async (x, y, colour, ms = 20000) => {
    for (let t = 0; t < ms; t += 250) {
      const objs = await E(() => window.ersa.objects());
      const o = objs.find(o => colour(o.rgba) && Math.abs(o.p[0] - x) < 0.08 && Math.abs(o.p[1] - y) < 0.06);
      if (o) return o;
      await sleep(250);
    }
    return null;
  };
  // The plan's dip case (scenarios/dip_or_place.plan.yaml): 15 transitions, from the start state.
  T.teachDip = async O => {
    const above = dz => [O[0], O[1], O[2] + dz];
    const S = T.step;
    await S('observe', 'applied:absolute_move', async () => { await T.guideTo([0.50, 0.05, 0.50]); await T.pin(0.03); });
    await S('branch', 'applied:branch', async () => T.key('3'));
    await S('dip_above', 'applied:object_relative_move', async () => { await T.guideTo(above(0.105)); await T.key('1'); });
    await S('dip_at', 'applied:relative_move', async () => { await T.guideTo(above(0.005)); await T.pin(-0.03); });
    await S('dip_closed', 'applied:gripper', async () => T.key('2'));
    await S('dip_saved', 'applied:save', async () => { await T.grab(); await sleep(1200); await T.twist(+1); });
    await S('dip_lifted', 'applied:relative_move', async () => { await T.guideTo(above(0.155)); await T.pin(-0.03); });
    await S('dip_over_container', 'applied:absolute_move', async () => { await T.guideTo([0.35, 0.40, 0.25]); await T.pin(0.03); });
    await S('dip_in_container', 'applied:absolute_move', async () => { await T.guideTo([0.35, 0.40, 0.095]); await T.pin(0.015); });
    await S('dip_out', 'applied:absolute_move', async () => { await T.guideTo([0.35, 0.40, 0.25]); await T.pin(0.03); });
    await S('dip_via', 'applied:absolute_move', async () => { await T.guideTo([0.50, 0.05, 0.20]); await T.pin(0.03); });
    await S('dip_restored', 'applied:restore', async () => { await T.twist(-1); });
    await S('dip_released', 'applied:gripper', async () => T.key('2'));
    await S('dip_clear', 'applied:relative_move', async () => { await T.guideTo(above(0.155)); await T.pin(-0.03); });
    await S('dip_home', 'applied:absolute_move', async () => { await T.guideTo([0.50, 0.05, 0.50]); await T.pin(0.03); });
    await S('link to observe', 'applied:link', async () => { await T.circleAbout([0.50, 0.05, 0.51], 0.05); });
    if (T.hand) await T.release();
  };
  // The plan's place case, from observe with a cube in view (a run stuck there): 12 transitions.
  // crosses: the crosses' [x, y], rightmost first; the rightmost holds the researcher's cube.
  T.teachPlace = async (O, crosses) => {
    const above = dz => [O[0], O[1], O[2] + dz];
    const c0 = crosses[0], c1 = crosses[1];
    const S = T.step;
    await S('place branch', 'applied:branch', async () => T.key('3'));
    await S('place_above', 'applied:object_relative_move', async () => { await T.guideTo(above(0.105)); await T.key('1'); });
    await S('place_at', 'applied:relative_move', async () => { await T.guideTo(above(0.005)); await T.pin(-0.03); });
    await S('place_closed', 'applied:gripper', async () => T.key('2'));
    await S('place_lifted', 'applied:relative_move', async () => { await T.guideTo(above(0.155)); await T.pin(-0.03); });
    await S('cross_check', 'applied:absolute_move', async () => { await T.guideTo([c0[0], c0[1], 0.24]); await T.pin(0.03); });
    await S('cross_occupied', 'applied:branch', async () => T.key('3'));
    await S('cross_next', 'applied:relative_move', async () => { await T.guideTo([c1[0], c1[1], 0.24]); await T.pin(-0.03); });
    await S('link to cross_check', 'applied:link', async () => { await T.circleAbout([c0[0], c0[1], 0.25], 0.05); });
    await T.guideTo([c1[0], c1[1], 0.24]);
    await S('cross free', 'applied:branch', async () => T.key('3'));
    await S('cross_at', 'applied:relative_move', async () => { await T.guideTo([c1[0], c1[1], 0.027]); await T.pin(-0.03); });
    await S('cross_released', 'applied:gripper', async () => T.key('2'));
    await S('cross_clear', 'applied:relative_move', async () => { await T.guideTo([c1[0], c1[1], 0.177]); await T.pin(-0.03); });
    await S('place_home', 'applied:absolute_move', async () => { await T.guideTo([0.50, 0.05, 0.50]); await T.pin(0.03); });
    await S('link to observe (place)', 'applied:link', async () => { await T.circleAbout([0.50, 0.05, 0.51], 0.05); });
    if (T.hand) await T.release();
  };
  return T;
}
