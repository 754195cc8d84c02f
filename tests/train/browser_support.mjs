// What the browser tests of `ersa train` share: their arguments, the server, the browser, the
// mouse on a wall-clock schedule, and the replay of the written session by `ersa program`.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

export const sleep = ms => new Promise(r => setTimeout(r, ms));

// --key value pairs; every name in `required` must be given.
export function parseArgs(name, required) {
  const args = {};
  for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
  for (const k of required)
    if (!args[k]) { console.error(`${name}: missing --${k}`); process.exit(2); }
  return args;
}

// check(cond, what) prints ok/FAIL and counts failures (checker.failures).
export function makeChecker() {
  const c = { failures: 0 };
  c.check = (cond, what) => { console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`); if (!cond) c.failures++; };
  return c;
}

// `ersa train SCENARIO --port 0 --out OUT`: its log lines, the URL it printed, its exit.
export async function startServer(name, ersa, scenario, out) {
  return startServing(name, ersa, ['train', scenario, '--port', '0', '--out', out, '--quit-after', '1500']);
}

// Any serving command of ersa (train, replay) given its arguments.
export async function startServing(name, ersa, argv) {
  const log = [];
  const proc = spawn(ersa, argv, { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, LP_NUM_THREADS: '1' } });
  let url = null;
  const onLine = buf => {
    for (const line of buf.toString().split('\n')) {
      if (!line) continue;
      log.push(line);
      const m = line.match(/open (http:\/\/[0-9.]+:\d+\/)/);
      if (m) url = m[1];
    }
  };
  proc.stdout.on('data', onLine);
  proc.stderr.on('data', onLine);
  const exit = new Promise(r => proc.on('exit', (code, sig) => r({ code, sig })));
  for (let i = 0; i < 600 && !url; ++i) await sleep(100);
  if (!url) { console.error(`${name}: the server printed no URL:\n` + log.join('\n')); proc.kill('SIGKILL'); process.exit(1); }
  // Ctrl-C, then the exit (null when it did not end within 30 s: killed).
  const stop = async () => {
    proc.kill('SIGINT');
    const ex = await Promise.race([exit, sleep(30000).then(() => null)]);
    if (!ex) proc.kill('SIGKILL');
    return ex;
  };
  return { log, url, stop };
}

// Debian's chromium, headless, software GL, in a throw-away profile.
export async function launchChromium(nodeModules, chromiumPath) {
  const require = createRequire(path.join(path.resolve(nodeModules), 'x.js'));
  const { chromium } = require('playwright-core');
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ersa-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath, headless: true, viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  const close = async () => { await context.close().catch(() => {}); fs.rmSync(profile, { recursive: true, force: true }); };
  return { context, close };
}

// The mouse through world points (the page maps them to the screen; horizontal drags land exactly
// on them, with Shift the vertical component) within `ms`: screen points first (one round trip),
// then the events on a wall-clock schedule, so a loaded machine makes each event slower, never the
// gesture longer than planned.
export async function moveThrough(page, points, ms) {
  const screens = await page.evaluate(ps => ps.map(p => window.ersa.screenOf(p)), points);
  const t0 = Date.now(), n = screens.length;
  for (let k = 0; k < n; ++k) {
    const due = t0 + ms * (k + 1) / n;
    if (Date.now() > due && k < n - 1) continue;  // behind: skip to the next due point
    await page.mouse.move(screens[k].x, screens[k].y);
    const wait = due - Date.now();
    if (wait > 0) await sleep(wait);
  }
}

// n points from a (exclusive) to b (inclusive).
export const line = (a, b, n) => Array.from({ length: n }, (_, k) => a.map((v, i) => v + (b[i] - v) * (k + 1) / n));

// One turn and a bit (1.08) of a horizontal circle of radius r about c, in 48 points.
export const circlePoints = (c, r) => Array.from({ length: 48 }, (_, k) => {
  const a = 2 * Math.PI * 1.08 * (k + 1) / 48;
  return [c[0] + r * Math.cos(a), c[1] + r * Math.sin(a), c[2]];
});

// `ersa program` on the written session; the live and the replayed program.json. Same structure
// and names, numbers within 1e-3 (m, quaternion components): the project's replay tolerance
// (tests/operator/test_teach_replay.cpp: 1 mm, 0.01 rad). A state made by GRIPPER records the
// arm's measured pose after the fingers moved, which the replay's physics reproduces to some
// micrometres, not bit for bit.
export function replaySession(ersa, out, work) {
  const rep = spawnSync(ersa, ['program', path.join(out, 'session.jsonl'), '--scenario', path.join(out, 'scenario.yaml'),
                               '--out', path.join(work, 'replay')], { encoding: 'utf8', env: { ...process.env, LP_NUM_THREADS: '1' } });
  if (rep.status !== 0) return { ok: false, error: rep.stderr };
  const live = JSON.parse(fs.readFileSync(path.join(out, 'program.json'), 'utf8'));
  const replayed = JSON.parse(fs.readFileSync(path.join(work, 'replay', 'program.json'), 'utf8'));
  let maxDiff = 0;
  const same = (x, y) => {
    if (typeof x === 'number' && typeof y === 'number') { maxDiff = Math.max(maxDiff, Math.abs(x - y)); return Math.abs(x - y) <= 1e-3; }
    if (Array.isArray(x)) return Array.isArray(y) && x.length === y.length && x.every((v, i) => same(v, y[i]));
    if (x && typeof x === 'object') return y && typeof y === 'object' && Object.keys(x).length === Object.keys(y).length &&
      Object.keys(x).every(k => same(x[k], y[k]));
    return x === y;
  };
  const equal = same(live, replayed);
  return { ok: true, live, replayed, same: equal, maxDiff };
}
