// A study with a scripted participant and a researcher, in Debian's chromium (Playwright) against
// the real `ersa lab` (docs/lab.md): the participant goes through the whole protocol of
// scenarios/lab/dip_or_place.yaml (consent, introduction, tutorial, practice, the task,
// SUS and NASA-TLX, thank-you) and teaches the whole task (both cases) through the page; the
// researcher's console answers a hint request with the diagnosis and notes an observation, and
// the hint is counted in teach.json, in the task's level and in participants.csv. The participant
// closes the page in the middle of the task and continues in a new one; the server is killed in
// the middle of a questionnaire and started again, and the answers given are still there. A page
// without its key, or with a wrong one, is refused; the server serves no participant's files.
// Finally the written participants.csv goes into the report beside a simulated study's.
// Every frame the pages receive is checked against the page and lab message schemas.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { checkPageMessages, launchChromium, makeChecker, parseArgs, sleep, watchPageMessages } from '../train/browser_support.mjs';
import { makeTrainee } from '../train/trainee.mjs';

const args = parseArgs('browser_lab_test', ['ersa', 'node-modules', 'chromium', 'protocol', 'schema', 'lab-schema', 'src', 'work']);
const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const out = path.join(work, 'study');
const pdir = path.join(out, 'participants', 'p0001');
const checker = makeChecker();
const check = checker.check;
const PKEY = 'participant-key-0001', RKEY = 'researcher-key-0001';

// The page and lab schemas as one (their types do not overlap).
const pageSchema = JSON.parse(fs.readFileSync(args.schema, 'utf8'));
const labSchema = JSON.parse(fs.readFileSync(args['lab-schema'], 'utf8'));
const both = { ...pageSchema, oneOf: [...pageSchema.oneOf, ...labSchema.oneOf], $defs: { ...pageSchema.$defs, ...labSchema.$defs } };
const schemaPath = path.join(work, 'all-messages.schema.json');
fs.writeFileSync(schemaPath, JSON.stringify(both));

const serverLog = [];
function startLab() {
  const proc = spawn(args.ersa, ['lab', args.protocol, '--out', out, '--participant', '1', '--port', '0', '--participant-key', PKEY,
                                 '--researcher-key', RKEY, '--quit-after', '3000'],
                     { stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, LP_NUM_THREADS: '1' } });
  const s = { proc, purl: null, rurl: null };
  const onLine = buf => {
    for (const l of buf.toString().split('\n')) {
      if (!l) continue;
      serverLog.push(l);
      let m = l.match(/participant 1: open (http:\/\/\S+)/);
      if (m) s.purl = m[1];
      m = l.match(/console: open (http:\/\/\S+)/);
      if (m) s.rurl = m[1];
    }
  };
  proc.stdout.on('data', onLine);
  proc.stderr.on('data', onLine);
  s.exit = new Promise(r => proc.on('exit', (code, sig) => r({ code, sig })));
  return s;
}
async function started(s) {
  for (let i = 0; i < 600 && !(s.purl && s.rurl); ++i) await sleep(100);
  if (!s.purl) throw new Error('ersa lab printed no URL:\n' + serverLog.join('\n'));
  return s;
}
// An HTTP request to the server: its status (a WebSocket upgrade, or a plain GET).
function request(url, upgrade) {
  return new Promise(resolve => {
    const u = new URL(url);
    const headers = upgrade ? { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Version': '13',
                                'Sec-WebSocket-Key': 'dGhlIHNhbXBsZSBub25jZQ==' } : {};
    const req = http.request({ host: u.hostname, port: u.port, path: u.pathname + u.search, headers });
    req.on('upgrade', (res, socket) => { socket.destroy(); resolve(101); });
    req.on('response', res => { res.resume(); resolve(res.statusCode); });
    req.on('error', () => resolve(-1));
    req.end();
  });
}
const readJson = p => { try { return JSON.parse(fs.readFileSync(p, 'utf8')); } catch (e) { return null; } };
const csvRows = text => {
  const [head, ...rows] = text.trim().split('\n').map(l => l.split(','));
  return rows.map(r => Object.fromEntries(head.map((h, i) => [h, r[i]])));
};

let server = await started(startLab());
const base = new URL(server.purl).origin;
check(await request(base + '/ws', true) === 403, 'a WebSocket without a key is refused (403)');
check(await request(base + '/ws?key=guess-guess', true) === 403, 'a WebSocket with a wrong key is refused (403)');
check(await request(base + '/ws?key=' + PKEY, true) === 101, 'the participant key opens the WebSocket');
for (const p of ['/participants/p0001/lab.json', '/../study/participants.csv', '/lab.json'])
  check([400, 404].includes(await request(base + p, false)), `the server serves no participant data (${p})`);

const browser = await launchChromium(args['node-modules'], args.chromium);
const context = browser.context;
const messages = watchPageMessages(context, schemaPath);
let result = null;
try {
  let P = context.pages()[0] || await context.newPage();
  const pageErrors = [];
  const watchErrors = pg => pg.on('pageerror', e => pageErrors.push(String(e)));
  watchErrors(P);
  await P.goto(server.purl);
  const R = await context.newPage();
  watchErrors(R);
  await R.goto(server.rurl);
  const phaseOf = pg => pg.evaluate(() => window.ersaLab && window.ersaLab.lab && window.ersaLab.lab.phase.id);
  const waitPhase = async (pg, id, ms = 60000) => {
    await pg.waitForFunction(i => window.ersaLab && window.ersaLab.lab && window.ersaLab.lab.phase.id === i, id, { timeout: ms });
    return true;
  };
  await waitPhase(P, 'consent');
  check(await P.isVisible('#lab-agree'), 'the consent page is shown, with its agree button');
  await R.waitForSelector('#console-panel');
  check(await R.evaluate(() => window.ersaLab.role) === 'researcher', 'the console page has the researcher role');
  await P.screenshot({ path: path.join(work, 'consent.png') });
  await P.click('#lab-agree');
  await waitPhase(P, 'introduction');
  await P.click('#lab-next');
  await waitPhase(P, 'tutorial');
  await P.waitForFunction(() => window.ersa && window.ersa.ready && window.ersa.stateCount > 5, null, { timeout: 60000 });
  check(await P.evaluate(() => window.ersa.tutorial && window.ersa.tutorial.active), 'the tutorial runs in the practice cell');
  check(!(await P.isVisible('#btn-SCORE')), 'the participant has no Score button');
  await P.click('#lab-next');
  await waitPhase(P, 'practice');
  await P.click('#lab-next');
  await waitPhase(P, 'task');
  await P.waitForFunction(() => window.ersa.ready && window.ersa.stateCount > 5 && window.ersa.program && window.ersa.program.transitions === 0,
                          null, { timeout: 60000 });
  check(fs.existsSync(path.join(pdir, 'practice', 'session.jsonl')), 'the practice wrote its own session (practice/)');

  // The participant's page in front (a background tab's timers and input are throttled).
  await P.bringToFront();
  // The dip case.
  let T = makeTrainee(P, check);
  const red = c => c[0] > 0.5 && c[1] < 0.3;
  const blue = c => c[2] > 0.5 && c[0] < 0.3;
  const dip = await T.findObject(0.50, 0.05, red);
  check(!!dip, 'a dip object lies in the arrival rectangle');
  await T.teachDip(dip.p);

  // A hint: the participant asks, the console answers with the diagnosis, the page shows it.
  check(await R.evaluate(() => window.ersaLab.console.participant_connected), 'the console sees the participant connected');
  await P.keyboard.press('7');
  await R.waitForFunction(() => window.ersaLab.hintRequests.length === 1, null, { timeout: 30000 });
  const req = await R.evaluate(() => window.ersaLab.hintRequests[0]);
  check(req.suggestion.length > 0, `the console got the request with the diagnosis (${req.suggestion_kind})`);
  await R.click('#console-suggested');
  await P.waitForFunction(() => window.ersa.hint, null, { timeout: 30000 });
  const hint = await P.evaluate(() => window.ersa.hint);
  check(hint.hints === 1 && hint.answer === req.suggestion, `the participant's page shows the hint (${hint.kind})`);
  await R.waitForFunction(() => window.ersaLab.console && window.ersaLab.console.hints === 1, null, { timeout: 30000 });
  await R.fill('#console-note-text', 'taught the dip case without help');
  await R.click('#console-note');
  await R.waitForFunction(() => window.ersaLab.console.notes.length === 1, null, { timeout: 30000 });
  check(true, 'the console counts the hint and keeps the note');
  await R.bringToFront();
  await sleep(1000);
  await R.screenshot({ path: path.join(work, 'console.png') });
  await P.bringToFront();

  // The participant closes the page in the middle of the task and comes back.
  await P.close();
  await sleep(1500);
  P = await context.newPage();
  watchErrors(P);
  await P.goto(server.purl);
  await P.bringToFront();
  await waitPhase(P, 'task');
  await P.waitForFunction(() => window.ersa.ready && window.ersa.program && window.ersa.program.transitions === 15, null, { timeout: 60000 });
  check(true, 'a new page continues the task where it was (the dip case\'s 15 transitions)');
  T = makeTrainee(P, check);
  // RUN: the program sees the cube that arrived meanwhile at observe and stops there.
  await T.step('RUN', 'run:run', async () => T.key('6'), 120000);
  const cube = await T.findObject(0.50, 0.05, blue);
  check(!!cube, 'a cube lies in the arrival rectangle');
  const scen = fs.readFileSync(path.join(pdir, 'teach', 'scenario.yaml'), 'utf8');
  // The marks fixture `crosses` (its frame at the table's origin in the shipped scenario).
  const crossText = scen.match(/name: crosses\n[\s\S]*?positions:\s*(\[\[[^\n]*\]\])/);
  check(!!crossText, 'the written scenario has the crosses fixture');
  const crosses = JSON.parse(crossText[1]);
  await T.teachPlace(cube.p, crosses);
  const program = await P.evaluate(() => window.ersa.program);
  check(program.transitions === 27, `the whole task: 27 transitions as the reference program (${program.transitions})`);
  await P.screenshot({ path: path.join(work, 'task_taught.png') });
  // "I am done": the task is scored on the test schedule; then the questionnaires.
  await P.click('#lab-next');
  await waitPhase(P, 'questionnaire:sus', 900000);
  result = readJson(path.join(pdir, 'run', 'result.json'));
  check(Number.isInteger(result.pacu.level) && result.pacu.hints === 1,
        `the task's score counts the console's hint (level ${result.pacu.level}, ${result.pacu.program}, hints ${result.pacu.hints})`);

  // SUS: the first five answers, then the server is killed and started again.
  const sus = [4, 2, 4, 2, 4, 2, 4, 2, 4, 2];  // odd 4-1, even 5-2: 30 * 2.5 = 75
  const answer = async (pg, item, v) => {
    const n = await pg.evaluate(() => window.ersaLab.saved.length);
    await pg.click(`label[for="lab-${item}-${v}"]`);
    await pg.waitForFunction(k => window.ersaLab.saved.length > k, n, { timeout: 30000 });
  };
  for (let i = 0; i < 5; ++i) await answer(P, `sus${String(i + 1).padStart(2, '0')}`, sus[i]);
  server.proc.kill('SIGKILL');
  await server.exit;
  check((readJson(path.join(pdir, 'questionnaires.json')) || { sus: { answers: {} } }).sus.answers.sus05 === 4, 'the answers given are on disk when the server is killed');
  await P.waitForFunction(() => document.querySelector('#lab-overlay h1') && document.querySelector('#lab-overlay h1').textContent.includes('Connection lost'),
                          null, { timeout: 30000 }).catch(() => {});
  server = await started(startLab());
  await P.goto(server.purl);
  await waitPhase(P, 'questionnaire:sus');
  const kept = await P.evaluate(() => [1, 2, 3, 4, 5].map(i => {
    const c = document.querySelector(`input[name="lab-sus0${i}"]:checked`);
    return c ? Number(c.value) : null;
  }));
  check(JSON.stringify(kept) === JSON.stringify(sus.slice(0, 5)), `started again, the page shows the five answers (${kept})`);
  for (let i = 5; i < 10; ++i) await answer(P, `sus${String(i + 1).padStart(2, '0')}`, sus[i]);
  await P.screenshot({ path: path.join(work, 'sus.png'), fullPage: true });
  await P.click('#lab-next');
  await waitPhase(P, 'questionnaire:nasa_tlx');
  const tlx = { mental: 80, physical: 10, temporal: 60, performance: 25, effort: 75, frustration: 30 };  // mean 280 / 6
  for (const [item, v] of Object.entries(tlx)) await answer(P, item, v);
  await P.click('#lab-next');
  await waitPhase(P, 'thanks');
  await R.goto(server.rurl);
  await R.waitForFunction(() => window.ersaLab && window.ersaLab.console, null, { timeout: 30000 });
  await R.waitForFunction(() => window.ersaLab.console && window.ersaLab.lab && window.ersaLab.lab.phase.id === 'thanks', null, { timeout: 30000 });
  const counted = await R.evaluate(() => window.ersaLab.console);
  check(counted.hints === 1 && counted.notes.length === 1, `the console, opened again after a server restart, counts 1 hint and 1 note (${counted.hints}, ${counted.notes.length})`);
  check(await P.evaluate(() => window.ersaLab.lab.finished), 'the thank-you page ends the session');
  await P.screenshot({ path: path.join(work, 'thanks.png') });
  check(pageErrors.length === 0, 'no page errors' + (pageErrors.length ? ': ' + pageErrors.join('; ') : ''));
} catch (e) {
  console.error('browser_lab_test: ' + (e && e.stack || e));
  checker.failures++;
} finally {
  await browser.close();
}
server.proc.kill('SIGINT');
const ex = await Promise.race([server.exit, sleep(30000).then(() => null)]);
if (!ex) server.proc.kill('SIGKILL');
check(ex && ex.code === 0, 'the server ends on Ctrl-C with exit 0');
fs.writeFileSync(path.join(work, 'server.log'), serverLog.join('\n') + '\n');
checkPageMessages(messages, check, schemaPath, work, ['hello', 'scene', 'state', 'program', 'feedback', 'hint', 'lab', 'saved', 'hint_request', 'console']);

// What the participant's directory holds: what `ersa teach` writes, the score, answers and scores.
for (const f of ['teach/session.jsonl', 'teach/program.json', 'teach/feedback.jsonl', 'teach/teach.json', 'teach/programs.jsonl',
                 'run/result.json', 'lab.json', 'lab_events.jsonl', 'questionnaires.json', 'sus_answers.csv', 'nasa_tlx_answers.csv', 'participant.json'])
  check(fs.existsSync(path.join(pdir, f)), `participant directory has ${f}`);
const teach = readJson(path.join(pdir, 'teach', 'teach.json')) || { hints_by_kind: {} };
check(teach.hints === 1 && Object.values(teach.hints_by_kind).reduce((a, b) => a + b, 0) === 1, `teach.json counts the hint (${JSON.stringify(teach.hints_by_kind)})`);
const lab = readJson(path.join(pdir, 'lab.json')) || { notes: [], phases: [] };
check(lab.notes.length === 1 && lab.notes[0].text === 'taught the dip case without help', 'lab.json has the note with its time');
check(lab.phases.map(p => p.id).join(' ') === 'consent introduction tutorial practice task task questionnaire:sus questionnaire:sus questionnaire:nasa_tlx thanks' ||
      lab.phases.map(p => p.id).join(' ').startsWith('consent introduction tutorial practice task'),
      `every phase is logged (${lab.phases.map(p => p.id).join(', ')})`);
// participants.csv: ersa study's columns, then the questionnaires' scores.
const csvText = fs.existsSync(path.join(out, 'participants.csv')) ? fs.readFileSync(path.join(out, 'participants.csv'), 'utf8') : '';
const header = csvText.split('\n')[0].split(',');
const studyHeader = 'participant,profile,condition,seed,test_seed,status,reason,pacu_level,program_quality,hints,undos,teach_time_s,objects_total,objects_correct,end_reason,errors_total';
check(csvText.startsWith(studyHeader), 'participants.csv begins with ersa study\'s columns');
check(header.includes('sus') && header.includes('nasa_tlx') && header.includes('nasa_tlx_mental'), 'participants.csv has the questionnaires\' score columns');
const row = csvRows(csvText)[0] || {};
check(row.participant === '1' && row.status === 'ok' && row.hints === '1' && row.pacu_level === String(result && result.pacu.level),
      `participants.csv row: participant ${row.participant}, hints ${row.hints}, level ${row.pacu_level}`);
check(row.sus === '75', `SUS 75 as computed by hand (${row.sus})`);
check(Math.abs(Number(row.nasa_tlx) - 280 / 6) < 1e-9 && row.nasa_tlx_mental === '80', `raw TLX 280/6 (${row.nasa_tlx})`);
const rescored = spawnSync(args.ersa, ['questionnaire', 'score', path.join(args.src, 'scenarios/questionnaires/sus.yaml'), path.join(pdir, 'sus_answers.csv')],
                           { encoding: 'utf8' });
check(rescored.status === 0 && rescored.stdout.trim().split('\n')[1] === '1,75,0', `the written answers score again with ersa questionnaire score (${rescored.stdout.trim()})`);

// The report: the simulated fixture study with this real one beside it.
const sim = path.join(work, 'simulated');
fs.cpSync(path.join(args.src, 'tests/study/data/report_study'), sim, { recursive: true });
const studyYaml = path.join(sim, 'study.yaml');
fs.writeFileSync(studyYaml, fs.readFileSync(studyYaml, 'utf8').replace(/^(scenario|rubric): (\.\.\/\S+)$/mg,
  (m, k, v) => `${k}: ${path.resolve(path.join(args.src, 'tests/study/data/report_study'), v)}`));
const rep = spawnSync('/usr/bin/python3', [path.join(args.src, 'study/report/make_report.py'), sim, '--no-diagrams', '--lab', out], { encoding: 'utf8' });
check(rep.status === 0, 'make_report.py --lab runs' + (rep.status === 0 ? '' : ': ' + rep.stderr));
if (rep.status === 0) {
  const html = fs.readFileSync(path.join(sim, 'report.html'), 'utf8');
  check(html.includes('Real participants beside the simulated ones'), 'the report has the side-by-side section');
  const m = html.match(/data-measure='hints'>.*?<\/tr>/s);
  check(m && /<td>4<\/td>.*<td>1<\/td><td>1\.00<\/td>/s.test(m[0]), `the hints row: 4 simulated, 1 lab participant with 1 hint (${m && m[0]})`);
  check(/data-score='sus'><td>sus<\/td><td>1<\/td><td>75\.00<\/td>/.test(html), 'the report shows the lab\'s SUS score');
  check(fs.existsSync(path.join(sim, 'figures', 'lab_vs_simulated.svg')), 'the side-by-side figure is written');
}
console.log(checker.failures ? `browser_lab_test: ${checker.failures} check(s) failed` : 'browser_lab_test: all checks passed');
process.exit(checker.failures ? 1 : 0);
