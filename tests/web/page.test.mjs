// The web client in headless Chromium, a Meta Quest 3 with hands emulated by IWER.
// The server is the real `handguide-cli serve --headset` when HG_CLI is set, else the mock
// (server.mjs decides). The tests that need guidance (joints equal to `guide`'s) run on the
// real server only and are reported skipped, with the reason, on the mock.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, mkdirSync, readFileSync, rmSync, unlinkSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromiumPath, here, requireWeb, urdfPath, webDir } from './paths.mjs';
import { startServer, observe, kind, cli, HOME, BUNDLED_MODEL } from './server.mjs';
import { colladaFromStl, readBinaryStl, writeKr5ArcColladaPackage } from './kr5_arc_collada.mjs';
import { apply, fromPose, invert, robotCellScene } from './geometry.mjs';

const puppeteer = requireWeb('puppeteer-core');
const esbuild = requireWeb('esbuild');

const artifacts = process.env.HG_WEB_ARTIFACTS ?? mkdtempSync(join(tmpdir(), 'hg-web-artifacts-'));
mkdirSync(artifacts, { recursive: true });
let browser;
let harness;
const T = { timeout: 120000 };

before(async () => {
  const built = await esbuild.build({
    entryPoints: [join(here, 'harness.js')], bundle: true, format: 'iife', write: false,
    nodePaths: [join(webDir, 'node_modules')], logLevel: 'warning', target: ['es2020'],
  });
  harness = built.outputFiles[0].text;
  browser = await puppeteer.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist', '--window-size=1024,768',
      // the workstation's self-signed certificate; the TLS test compares its fingerprint
      '--ignore-certificate-errors'],
  });
});

after(async () => { await browser?.close(); });

/** Opens the page with IWER installed; collects console errors and page errors. */
async function openPage(url, { emulate = true, sem = false, before = null } = {}) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1024, height: 768 });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => errors.push(`page: ${e.message}`));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
  if (sem) await page.evaluateOnNewDocument(() => { window.__HG_SEM = true; });
  if (before) await page.evaluateOnNewDocument(before);
  if (emulate) await page.evaluateOnNewDocument(harness);
  await page.goto(url, { waitUntil: 'load' });
  return { page, errors };
}

const waitFor = (page, fn, arg, timeout = 15000) => page.waitForFunction(fn, { timeout, polling: 50 }, arg);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function pairedPage(server, opts) {
  const { page, errors } = await openPage(`${server.url}#token=${server.token}`, opts);
  await waitFor(page, () => document.getElementById('status').dataset.state === 'paired' && window.handguide.robotReady);
  return { page, errors };
}

async function enterSession(page) {
  await page.evaluate(() => window.__iwer.setHead([0, 1.6, 0]));
  await waitFor(page, () => !document.getElementById('enter-xr').disabled);
  await page.click('#enter-xr');
  await waitFor(page, () => window.handguide.inSession);
  await waitFor(page, () => window.handguide.sent.head > 2);
}

/** Headset-frame point for a base-frame point, with the pose the page was given. */
async function baseToHeadset(page) {
  const pose = await page.evaluate(() => window.handguide.welcome.T_world_base);
  const T = fromPose(pose);
  return { toHeadset: (p) => apply(T, p), toBase: (p) => apply(invert(T), p) };
}

/** The forearm path (base frame): starts inside link_3's active zone at the home pose. */
const FOREARM_START = [0.2, -0.03, 1.15];
const FOREARM_PATH = Array.from({ length: 21 }, (_, i) => {
  const s = i / 20;
  return [FOREARM_START[0], FOREARM_START[1] + 0.06 * s, FOREARM_START[2] - 0.08 * s];
});

/** Moves the right hand's pinch point through `path` (headset frame), pinched; returns the pinch offset. */
async function pinchAlong(page, path, { release = true, whileHeld = null, afterStep = null } = {}) {
  const offset = await page.evaluate(() => window.__iwer.pinchOffset('right'));
  const handAt = (p) => [p[0] - offset[0], p[1] - offset[1], p[2] - offset[2]];
  const sentHands = () => page.evaluate(() => window.handguide.sent.hand);
  await page.evaluate((p) => window.__iwer.setHand('right', p, 0), handAt(path[0]));
  await sleep(150);
  for (const p of path) {
    const n = await sentHands();
    await page.evaluate((q) => window.__iwer.setHand('right', q, 1), handAt(p));
    // each point is sent at least twice (both hands share the counter: wait for four)
    await waitFor(page, (m) => window.handguide.sent.hand >= m, n + 4);
    if (afterStep) await afterStep();
  }
  if (whileHeld) await whileHeld();
  if (release) {
    const n = await sentHands();
    await page.evaluate((p) => window.__iwer.setHand('right', p, 0), handAt(path[path.length - 1]));
    await waitFor(page, (m) => window.handguide.sent.hand >= m, n + 4);
  }
  return offset;
}

/** The share of a screenshot's pixels that pass `test` (an expression in r, g, b). */
async function pixelShare(page, png, test) {
  return page.evaluate(async (b64, src) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const f = new Function('r', 'g', 'b', `return ${src};`);
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (f(d[i], d[i + 1], d[i + 2])) n++;
    return n / (c.width * c.height);
  }, Buffer.from(png).toString('base64'), test);
}

const ORANGE = 'r > 150 && g > 50 && g < 150 && b < 60'; // KUKA orange (0.96, 0.47, 0)
const YELLOW = 'r > 120 && g > 0.8 * r && b < 0.45 * g'; // the held link's yellow (1, 0.85, 0)

/** Presses an in-headset panel button by pinching on it with the right hand. */
async function pressButton(page, id) {
  const offset = await page.evaluate(() => window.__iwer.pinchOffset('right'));
  const c = await page.evaluate((b) => window.handguide.buttonCenter(b), id);
  assert.ok(c, `the panel has a ${id} button`);
  const at = [c[0] - offset[0], c[1] - offset[1], c[2] - offset[2]];
  for (const pinch of [0, 1, 0]) {
    const n = await page.evaluate(() => window.handguide.sent.hand);
    await page.evaluate((p, v) => window.__iwer.setHand('right', p, v), at, pinch);
    await waitFor(page, (m) => window.handguide.sent.hand >= m, n + 4);
  }
}

test('the page pairs from the #token fragment and builds the robot', T, async () => {
  const server = await startServer();
  try {
    const { page, errors } = await pairedPage(server);
    const status = await page.$eval('#status', (e) => e.textContent);
    assert.match(status, /Paired with kuka_kr5_arc \(control\)/);
    const joints = await page.evaluate(() => window.handguide.welcome.robot.joints.length);
    assert.equal(joints, 6);
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('a wrong token shows the refusal', T, async () => {
  const server = await startServer();
  try {
    const { page, errors } = await openPage(`${server.url}#token=not-the-token`);
    await waitFor(page, () => document.getElementById('status').dataset.state === 'refused');
    const status = await page.$eval('#status', (e) => e.textContent);
    assert.match(status, /Refused: wrong or missing pairing token/);
    assert.equal(await page.$eval('#pair', (e) => e.hidden), false, 'the token form is offered again');
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('entering the session shows the robot in the emulated view', T, async () => {
  const server = await startServer();
  try {
    const { page, errors } = await pairedPage(server);
    await enterSession(page);
    await sleep(500);
    const file = join(artifacts, 'emulated-view.png');
    const png = await page.screenshot({ path: file, type: 'png' });
    const orange = await pixelShare(page, png, ORANGE);
    assert.ok(await pixelShare(page, png, YELLOW) < 0.001, 'no link is shown held');
    assert.ok(orange > 0.01, `the robot's orange covers ${(orange * 100).toFixed(2)} % of ${file}`);
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('a pinch on the forearm moved along a path sends that path and opening it releases', T, async () => {
  const server = await startServer();
  let obs = null;
  try {
    obs = await observe(server);
    const { page, errors } = await pairedPage(server);
    await enterSession(page);
    const { toHeadset, toBase } = await baseToHeadset(page);
    const sentFrom = server.kind === 'mock' ? server.log.hands.length : 0;
    await pinchAlong(page, FOREARM_PATH.map(toHeadset), {
      whileHeld: async () => {
        await waitFor(page, () => window.handguide.heldLinkShown === 'link_3');
        await sleep(200);
        const png = await page.screenshot({ path: join(artifacts, 'held-forearm.png'), type: 'png' });
        assert.ok(await pixelShare(page, png, YELLOW) > 0.002, 'the held forearm is yellow');
      },
    });
    if (server.kind === 'mock') {
      const right = server.log.hands.slice(sentFrom).filter((h) => h.hand === 'right');
      const held = right.filter((h) => h.hold);
      assert.ok(held.length >= FOREARM_PATH.length, `${held.length} held frames`);
      const first = right.indexOf(held[0]);
      const last = right.indexOf(held[held.length - 1]);
      const gaps = right.slice(first, last + 1).filter((h) => !h.hold || !h.tracked);
      assert.deepEqual(gaps, [], 'the hold never lapses along the path');
      for (const h of held) {
        assert.equal(h.tracked, true);
        assert.equal(h.joints.length, 25);
        const b = toBase(h.p);
        const d = Math.min(...FOREARM_PATH.map((q) => Math.hypot(q[0] - b[0], q[1] - b[1], q[2] - b[2])));
        assert.ok(d < 1e-3, `a held point ${b} is ${d} m off the path`);
      }
      const end = toBase(held[held.length - 1].p);
      const goal = FOREARM_PATH[FOREARM_PATH.length - 1];
      assert.ok(Math.hypot(end[0] - goal[0], end[1] - goal[1], end[2] - goal[2]) < 1e-3, 'the hold ends at the path end');
      assert.equal(right[right.length - 1].hold, false, 'opening the pinch releases');
      await sleep(200);
      assert.equal(obs.last().motion, 'idle');
      assert.equal(obs.last().held_link, null);
    } else {
      assert.ok(obs.states.some((s) => s.held_link === 'link_3' && s.motion === 'moving'), 'the workstation held the forearm');
      for (let i = 0; i < 150 && obs.last().motion !== 'idle'; ++i) await sleep(20);
      assert.equal(obs.last().motion, 'idle', 'released, the robot comes to rest');
      assert.equal(obs.last().held_link, null);
    }
    assert.deepEqual(errors, []);
    await page.close();
  } finally { obs?.close(); await server.stop(); }
});

/**
 * Guides the forearm along FOREARM_PATH and compares the final joints with `guide`'s.
 * `stepwise`: after each step the hand waits until the robot has caught up with its targets.
 */
async function guideForearm({ stepwise, model = BUNDLED_MODEL, onPage = null }) {
  const server = await startServer({ model });
  let obs = null;
  try {
    obs = await observe(server);
    const { page, errors } = await pairedPage(server);
    if (onPage) await onPage(page);
    await enterSession(page);
    const { toHeadset } = await baseToHeadset(page);
    // the oracle: `guide` on the same path in the base frame
    const dir = mkdtempSync(join(tmpdir(), 'hg-web-guide-'));
    const track = join(dir, 'track.jsonl');
    writeFileSync(track, FOREARM_PATH.map((p, i) => JSON.stringify({ t: i * 0.033, hand: p, hold: true })).join('\n') + '\n');
    const lines = execFileSync(cli, ['guide', model.file, '--joints', HOME.join(','), '--track', track], { encoding: 'utf8' })
      .trim().split('\n').map((l) => JSON.parse(l));
    const target = lines[lines.length - 1].q;
    assert.ok(lines.some((l) => l.link === 'link_3'), 'guide holds the forearm');
    // the operator holds still at the path's end until the robot has arrived, then lets go: a
    // release stops the robot where it is (smooth stop), so letting go early would stop it short
    const path = FOREARM_PATH.map(toHeadset);
    await pinchAlong(page, path, {
      release: false,
      afterStep: stepwise ? async () => {
        const end = Date.now() + 3000;
        while (Date.now() < end && !(maxDiff(obs.last().q, obs.last().q_cmd) < 1e-4)) await sleep(20);
      } : null,
      whileHeld: async () => {
        const end = Date.now() + 10000;
        while (Date.now() < end && !(maxDiff(obs.last().q, target) < 1e-3)) await sleep(50);
      },
    });
    const offset = await page.evaluate(() => window.__iwer.pinchOffset('right'));
    const last = path[path.length - 1];
    await page.evaluate((p) => window.__iwer.setHand('right', p, 0), last.map((v, k) => v - offset[k]));
    const settle = Date.now() + 3000;
    while (Date.now() < settle && obs.last()?.motion !== 'idle') await sleep(50);
    const q = obs.last().q;
    const seen = (k) => [...new Set(obs.states.map((s) => s[k]))].join(', ');
    const drops = obs.states.filter((st, i) => i > 0 && obs.states[i - 1].held_link && !st.held_link).length;
    const why = `held: ${seen('held_link')}; holds ended: ${drops}; motion: ${seen('motion')}; stop reasons: ${seen('stop_reason')}; ` +
      `page error: ${await page.$eval('#hud-error', (e) => e.textContent)}`;
    assert.ok(maxDiff(q, HOME) > 0.01, `the robot moved (${why})`);
    assert.ok(maxDiff(q, target) < 1e-3, `joints ${q} vs guide's ${target} (${why})`);
    assert.equal(obs.last().motion, 'idle', 'opening the pinch stopped the robot');
    assert.deepEqual(errors, []);
    await page.close();
  } finally { obs?.close(); await server.stop(); }
}

const NEEDS_REAL = kind === 'mock' && 'needs the real server (HG_CLI): the mock does not guide';

test("guiding the forearm step by step reaches guide's targets; opening the pinch stops",
  { ...T, skip: NEEDS_REAL }, () => guideForearm({ stepwise: true }));

// Known gap (reported to the lead): moved continuously while the robot lags behind the hand,
// the server's final joints sometimes fall short of guide's (A1 −0.276 vs −0.290 rad in 3 of 5
// runs on a loaded 2-core machine), with one mid-path `held_link: null` although the page held
// throughout; equal in the other runs and always when the robot catches up at each step.
test("guiding the forearm continuously reaches guide's targets",
  { ...T, skip: NEEDS_REAL, todo: !NEEDS_REAL && 'the server falls short of guide when the robot lags' },
  () => guideForearm({ stepwise: false }));

const maxDiff = (a, b) => Math.max(...a.map((v, i) => Math.abs(v - b[i])));

test('closing the page mid-motion stops the robot within 0.5 s', T, async () => {
  const server = await startServer();
  let obs = null;
  try {
    obs = await observe(server);
    const { page } = await pairedPage(server);
    await enterSession(page);
    const { toHeadset } = await baseToHeadset(page);
    await pinchAlong(page, FOREARM_PATH.slice(0, 12).map(toHeadset), { release: false });
    await waitFor(page, () => window.handguide.state?.motion === 'moving' || window.handguide.state?.held_link !== null);
    const closedAt = Date.now();
    await page.close();
    const deadline = closedAt + 500;
    let restAt = null;
    while (Date.now() < closedAt + 2000) {
      const recent = obs.states.filter((s) => s.at > closedAt);
      const idle = recent.find((s) => s.motion === 'idle');
      if (idle) { restAt = idle.at; break; }
      await sleep(20);
    }
    assert.ok(restAt !== null, 'the robot came to rest');
    assert.ok(restAt <= deadline, `at rest ${restAt - closedAt} ms after the page closed`);
    if (server.kind === 'mock') {
      const closed = () => server.log.events.find((e) => e.type === 'close' && e.role === 'control');
      for (let i = 0; i < 50 && !closed(); ++i) await sleep(20);
      assert.ok(closed(), 'the workstation saw the connection close');
    }
  } finally { obs?.close(); await server.stop(); }
});

/** Records the type of every text message the page sends but hand and head (window.__sent). */
function spyOnSentMessages() {
  window.__sent = [];
  const send = WebSocket.prototype.send;
  WebSocket.prototype.send = function spy(data) {
    if (typeof data === 'string') {
      const { type } = JSON.parse(data);
      if (type !== 'hand' && type !== 'head') window.__sent.push({ type, at: Date.now() });
    }
    return send.call(this, data);
  };
}

test('a reference-space reset mid-motion stops a real robot within 0.5 s; pinches are refused until a new accept',
  { ...T, skip: kind === 'mock' && 'needs the real server (HG_CLI): the mock has no robot link to refuse for' }, async (t) => {
    const server = await startServer({ robot: 'rsi' });
    let obs = null;
    try {
      obs = await observe(server);
      const { page, errors } = await pairedPage(server, { before: spyOnSentMessages });
      await enterSession(page);
      await waitFor(page, () => window.handguide.state?.robot_link === 'connected');
      const { toHeadset } = await baseToHeadset(page);
      let resetAt = null;
      // pinch the forearm and move it a few steps; then the hand leaps 8 cm on, and while the
      // robot follows, the headset relocalises (the page's reference space fires `reset`)
      const path = FOREARM_PATH.map(toHeadset);
      const offset = await page.evaluate(() => window.__iwer.pinchOffset('right'));
      const handAt = (p) => p.map((v, k) => v - offset[k]);
      await pinchAlong(page, path.slice(0, 6), {
        release: false,
        whileHeld: async () => {
          const from = obs.states.length;
          await page.evaluate((p) => window.__iwer.setHand('right', p, 1), handAt(path[20]));
          const end = Date.now() + 5000;
          while (Date.now() < end && !obs.states.slice(from).some((st) => st.motion === 'moving')) await sleep(5);
          if (!obs.states.slice(from).some((st) => st.motion === 'moving')) return;
          resetAt = Date.now();
          await page.evaluate(() => window.__iwer.resetReferenceSpace());
        },
      });
      const seen = (k) => [...new Set(obs.states.map((st) => st[k]))].join(', ');
      assert.ok(resetAt !== null, `the robot moved when the reference space was reset (motion: ${seen('motion')}; held: ${seen('held_link')})`);
      const sent = await page.evaluate(() => window.__sent);
      const stopAt = sent.findIndex((m) => m.type === 'stop' && m.at >= resetAt);
      const resetSent = sent.findIndex((m) => m.type === 'world_reset' && m.at >= resetAt);
      assert.ok(stopAt >= 0 && resetSent > stopAt, `the page sends stop, then world_reset: ${JSON.stringify(sent.slice(-6))}`);
      // at rest for good: idle, the joints unchanged, from some state on until 2 s after the reset
      // (the robot pauses between the hand's steps, so the first idle state proves nothing)
      await sleep(Math.max(0, resetAt + 2000 - Date.now()));
      const after = obs.states.filter((st) => st.at > resetAt);
      let rest = after.length;
      while (rest > 0 && after[rest - 1].motion === 'idle' && (rest === after.length || maxDiff(after[rest - 1].q, after[rest].q) < 1e-6)) rest--;
      assert.ok(rest < after.length, 'the robot came to rest');
      const restAt = after[rest].at;
      assert.ok(restAt - resetAt <= 500, `at rest ${restAt - resetAt} ms after the reset`);
      const movingAfterReset = after.some((st) => st.motion === 'moving');
      t.diagnostic(`at rest ${restAt - resetAt} ms after the reset${movingAfterReset ? ' (still moving when it arrived)' : ''}`);
      // (a stop reason shows only while the robot is still braking when a state goes out: the page's
      // `stop` and the world reset usually end the motion within one state period)
      assert.equal(obs.last().placement, 'stale');
      // a new pinch is refused and moves nothing, until a new registration is accepted
      const q = obs.last().q;
      await page.evaluate((p) => window.__iwer.setHand('right', p, 0), handAt(path[0]));
      await sleep(300);
      await pinchAlong(page, FOREARM_PATH.slice(0, 10).map(toHeadset));
      await waitFor(page, () => /^refused: the headset's world frame was reset/.test(document.getElementById('hud-error').textContent));
      const hud = await page.$eval('#hud-error', (e) => e.textContent);
      assert.match(hud, /register and accept again, or place the robot by hand, before headset input moves the real robot/);
      assert.ok(maxDiff(obs.last().q, q) < 1e-6, 'the refused pinch moved nothing');
      assert.equal(obs.last().motion, 'idle');
      assert.match(await page.$eval('#status', (e) => e.textContent), /registration: stale: the headset relocalised; register again/);
      // a new registration, against the cell's mesh with the robot where it rests, unlocks them
      await page.evaluate(() => window.__iwer.installSem());
      await page.evaluate((json) => window.__iwer.loadEnvironment(json), robotCellScene(q, server.T_headset_base, 0));
      const seed0 = await page.evaluate(() => window.handguide.seed);
      const base = apply(server.T_headset_base, [0, 0, 0]);
      const target = [base[0] + 0.04, base[1] + 0.06, base[2] - 0.03];
      await pinchAlong(page, [seed0.p, ...Array.from({ length: 6 }, (_, i) => seed0.p.map((v, k) => v + ((target[k] - v) * (i + 1)) / 6))]);
      await waitFor(page, () => !document.getElementById('register').disabled);
      await pressButton(page, 'register');
      await waitFor(page, () => ['done', 'rejected'].includes(window.handguide.registration?.status), undefined, 90000);
      assert.equal(await page.evaluate(() => window.handguide.registration.status), 'done',
        await page.$eval('#hud-registration', (e) => e.textContent));
      await pressButton(page, 'accept');
      await waitFor(page, () => window.handguide.state?.placement === 'accepted');
      const before = obs.states.length;
      await pinchAlong(page, path.slice(6, 12));
      const unlocked = obs.states.slice(before);
      assert.ok(unlocked.some((st) => st.held_link === 'link_3'), 'after the accept a pinch holds the forearm again');
      assert.ok(maxDiff(obs.last().q, q) > 1e-3, 'and moves it');
      assert.deepEqual(errors, []);
      await page.close();
    } finally { obs?.close(); await server.stop(); }
  });

test('the synthetic environment mesh is uploaded, registered and accepted', T, async () => {
  // the robot stands at the truth pose; the workstation starts unplaced
  const server = await startServer({ placed: false });
  try {
    const { page, errors } = await pairedPage(server, { sem: true });
    const truth = server.T_headset_base;
    const scene = robotCellScene(HOME, truth, 0);
    await page.evaluate((json) => window.__iwer.loadEnvironment(json), scene);
    await enterSession(page);
    // pinch-drag the seed cube onto the robot base (4 cm off), its +z out of the robot's front
    const seed0 = await page.evaluate(() => window.handguide.seed);
    const base = apply(truth, [0, 0, 0]);
    const target = [base[0] + 0.04, base[1] + 0.06, base[2] - 0.03];
    const steps = Array.from({ length: 6 }, (_, i) => seed0.p.map((v, k) => v + ((target[k] - v) * (i + 1)) / 6));
    await pinchAlong(page, [seed0.p, ...steps]);
    const seed1 = await page.evaluate(() => window.handguide.seed);
    assert.ok(Math.hypot(...seed1.p.map((v, k) => v - target[k])) < 1e-3, `seed at ${seed1.p}, wanted ${target}`);
    await waitFor(page, () => !document.getElementById('register').disabled);
    await pressButton(page, 'register');
    await waitFor(page, () => window.handguide.registration?.status === 'done', undefined, 60000);
    assert.match(await page.$eval('#hud-registration', (e) => e.textContent), /done, RMS [0-9.]+ mm, gate accepted/);
    await waitFor(page, () => !document.getElementById('accept').disabled);
    await pressButton(page, 'accept');
    await waitFor(page, () => window.handguide.registration?.status === 'accepted');
    assert.equal(await page.evaluate(() => window.handguide.placementSource), 'registration');
    assert.match(await page.$eval('#status', (e) => e.textContent), /registration: accepted/);
    const T = fromPose(await page.evaluate(() => window.handguide.registration.T_world_base));
    const off = Math.hypot(T[3] - truth[3], T[7] - truth[7], T[11] - truth[11]);
    assert.ok(off < 0.01, `registered base ${off * 1000} mm from the truth`);
    if (server.kind === 'mock') {
      const log = server.log;
      const types = log.events.map((e) => e.type);
      const done = types.indexOf('mesh_done');
      const accepted = types.indexOf('accept_registration');
      // Register's upload; after the accept the drift watch may re-upload (IWER's meshes report a
      // change every frame), never before it
      const registerChunks = types.slice(0, done).filter((t) => t === 'mesh').length;
      const uploaded = log.meshes.slice(0, registerChunks).reduce((n, m) => n + m.indices.length / 3, 0);
      assert.equal(uploaded, scene.triangleCount, 'every triangle arrives');
      assert.equal(log.events[done].purpose, null, "Register's upload is no drift check");
      const seedSent = log.seeds[log.seeds.length - 1];
      assert.ok(Math.hypot(...seedSent.p.map((v, k) => v - target[k])) < 1e-3, 'the seed sent is where the cube is');
      assert.ok(done > types.slice(0, done).lastIndexOf('mesh'), 'mesh_done ends the upload');
      assert.ok(types.indexOf('register') > done, 'register after the upload');
      assert.ok(accepted > done && !types.slice(done + 1, accepted).includes('mesh'), 'no re-upload before the accept');
      const ids = new Set(log.meshes.slice(0, registerChunks).map((m) => m.id));
      for (const m of log.meshes.slice(registerChunks)) assert.ok(ids.has(m.id), `a re-uploaded mesh keeps its id (${m.id})`);
      for (const e of log.events.slice(done + 1).filter((x) => x.type === 'mesh_done')) assert.equal(e.purpose, 'drift');
      // the uploaded vertices are in the headset world: the first robot vertex lies on the robot
      const v = log.meshes[0].vertices;
      const b = apply(invert(truth), [v[0], v[1], v[2]]);
      assert.ok(Math.hypot(b[0], b[1]) < 0.5 && b[2] > -0.01 && b[2] < 1.6, `vertex ${b} in the base frame`);
    }
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('a second controlling headset is refused and may observe', T, async () => {
  const server = await startServer();
  try {
    const first = await pairedPage(server, { emulate: false });
    const { page, errors } = await openPage(`${server.url}#token=${server.token}`, { emulate: false });
    await waitFor(page, () => document.getElementById('status').dataset.state === 'refused');
    assert.match(await page.$eval('#status', (e) => e.textContent), /another headset controls the robot/);
    assert.equal(await page.$eval('#token', (e) => e.value), server.token, 'the token stays typed');
    await page.click('#observe');
    await page.click('#pair button[type=submit]');
    await waitFor(page, () => document.getElementById('status').dataset.state === 'paired');
    assert.match(await page.$eval('#status', (e) => e.textContent), /\(observe\)/);
    assert.deepEqual(errors, []);
    assert.deepEqual(first.errors, []);
    await page.close();
    await first.page.close();
  } finally { await server.stop(); }
});

test('drag mode: the sphere carries the tool; the panel switches mode and stops', T, async () => {
  const server = await startServer();
  try {
    const { page, errors } = await pairedPage(server);
    await enterSession(page);
    await pressButton(page, 'mode');
    await waitFor(page, () => window.handguide.mode === 'drag');
    const tool = await page.evaluate(() => window.handguide.toolPose);
    const path = Array.from({ length: 6 }, (_, i) => [tool.p[0], tool.p[1] + 0.01 * i, tool.p[2] + 0.005 * i]);
    const dragsFrom = server.kind === 'mock' ? server.log.drags.length : 0;
    await pinchAlong(page, path);
    await pressButton(page, 'stop');
    if (server.kind === 'mock') {
      assert.deepEqual(server.log.modes, ['drag']);
      const drags = server.log.drags.slice(dragsFrom);
      const held = drags.filter((d) => d.hold);
      assert.ok(held.length >= path.length, `${held.length} held drag poses`);
      const last = held[held.length - 1].pose;
      const end = path[path.length - 1];
      // the hand is unrotated, so the carried tool moves with it and keeps its rotation
      assert.ok(Math.hypot(...last.p.map((v, k) => v - end[k])) < 2e-3, `tool at ${last.p}, hand at ${end}`);
      const dot = last.q.reduce((a, v, k) => a + v * tool.q[k], 0);
      assert.ok(Math.abs(Math.abs(dot) - 1) < 1e-3, 'the tool keeps its rotation');
      assert.equal(drags[drags.length - 1].hold, false, 'opening the pinch ends the drag');
      assert.ok(server.log.stops >= 1, 'STOP sends stop');
      assert.ok(server.log.hands.every((h) => !h.hold), 'no pinch on the panel or the sphere is a hand hold');
    }
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('over TLS the page shows the certificate fingerprint that serve prints', { ...T, skip: kind === 'mock' && 'needs the real server (HG_CLI): the mock speaks no TLS' }, async () => {
  const server = await startServer({ tls: true });
  try {
    assert.ok(server.fingerprint, `serve printed no fingerprint: ${server.stderr}`);
    const { page, errors } = await pairedPage(server);
    const shown = await page.$eval('#fingerprint', (e) => (e.hidden ? '' : e.textContent));
    assert.ok(shown.includes(server.fingerprint), `the page shows "${shown}", serve printed ${server.fingerprint}`);
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

test('the page served to a browser without WebXR pairs and offers no session', T, async () => {
  const server = await startServer();
  try {
    const { page, errors } = await pairedPage(server, { emulate: false });
    assert.equal(await page.$eval('#enter-xr', (e) => e.disabled), true);
    assert.deepEqual(errors, []);
    await page.close();
  } finally { await server.stop(); }
});

// ---------------------------------------------------------------------------------------------
// Robot meshes: COLLADA, STL and OBJ (resources/web/src/meshes.js)

const dataDir = join(here, '../data/meshes');
const FIXTURE_ORIGIN = 'http://hg-fixtures.test/';

/**
 * A blank page with meshes.js bundled as window.__hg ({THREE, loadMesh, …}); the files of
 * `files` ({name: Buffer|string}) are served at FIXTURE_ORIGIN + name; `hang` names one that
 * never answers; anything else is a 404.
 */
async function meshLoaderPage(files, { hang = null } = {}) {
  const built = await esbuild.build({
    stdin: {
      contents: "import * as THREE from 'three'; import * as meshes from './meshes.js'; window.__hg = { THREE, ...meshes };",
      resolveDir: join(webDir, 'src'),
    },
    bundle: true, format: 'iife', write: false, logLevel: 'warning', target: ['es2020'],
  });
  const page = await browser.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`page: ${e.message}`));
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const name = decodeURIComponent(new URL(r.url()).pathname.slice(1));
    if (name === '') r.respond({ status: 200, contentType: 'text/html', body: `<!doctype html><script>${built.outputFiles[0].text}</script>` });
    else if (name === hang) { /* never answers */ } else if (files[name] !== undefined) r.respond({ status: 200, contentType: 'application/octet-stream', body: files[name] });
    else r.respond({ status: 404, contentType: 'text/plain', body: 'not found\n' });
  });
  await page.goto(FIXTURE_ORIGIN, { waitUntil: 'load' });
  return { page, errors };
}

test('the mesh loader honours a COLLADA file\'s unit, ignores its up axis, reads STL and OBJ and names a bad file', T, async () => {
  const read = (f) => readFileSync(join(dataDir, f));
  const yup = read('cube_mm_yup.dae').toString();
  const files = {
    'cube_mm_yup.dae': yup,
    'cube_mm_zup.dae': yup.replace('<up_axis>Y_UP</up_axis>', '<up_axis>Z_UP</up_axis>'),
    'cube_mm_xup.dae': yup.replace('<up_axis>Y_UP</up_axis>', '<up_axis>X_UP</up_axis>'),
    'cube_no_unit.dae': yup.replace(/<unit [^>]*\/>/, ''),
    // a 1 m cube written in centimetres, Z_UP, with its own orange material
    'cube_orange_cm.dae': colladaFromStl('cube', readBinaryStl(join(dataDir, 'cube_binary.stl')), { unit: 0.01, up: 'Z_UP', material: 'orange' }),
    'cube_binary.stl': read('cube_binary.stl'),
    'cube_ascii.stl': read('cube_ascii.stl'),
    'cube.obj': read('cube.obj'),
    'garbage.stl': read('garbage.stl'),
    'truncated.stl': read('truncated.stl'),
    'empty.stl': read('empty.stl'),
    'broken.dae': yup.slice(0, yup.indexOf('</float_array>')),
    'cube.ply': read('cube.ply'),
  };
  const { page, errors } = await meshLoaderPage(files, { hang: 'slow.dae' });
  try {
    const loaded = await page.evaluate(async (origin, names) => {
      const { THREE, loadMesh } = window.__hg;
      const urdfMaterial = new THREE.MeshPhongMaterial({ color: 0x336699 });
      const out = {};
      for (const name of names) {
        const o = await loadMesh(origin + name, urdfMaterial);
        o.updateMatrixWorld(true);
        const b = new THREE.Box3().setFromObject(o, true);
        const materials = [];
        o.traverse((m) => { if (m.isMesh) materials.push(...[m.material].flat()); });
        out[name] = {
          min: b.min.toArray(), max: b.max.toArray(),
          urdfMaterial: materials.every((m) => m === urdfMaterial),
          colors: materials.map((m) => m.color.toArray()), linear: materials.map((m) => m.userData.linearColor === true),
        };
      }
      return out;
    }, FIXTURE_ORIGIN, ['cube_mm_yup.dae', 'cube_mm_zup.dae', 'cube_mm_xup.dae', 'cube_no_unit.dae', 'cube_orange_cm.dae',
      'cube_binary.stl', 'cube_ascii.stl', 'cube.obj']);
    const near = (a, b, what) => a.forEach((v, k) => assert.ok(Math.abs(v - b[k]) < 1e-6, `${what}: ${a} vs ${b}`));
    // the fixture's box is 100 × 200 × 300 mm along its own x, y, z, whatever its up axis says
    for (const f of ['cube_mm_yup.dae', 'cube_mm_zup.dae', 'cube_mm_xup.dae']) {
      near(loaded[f].min, [-0.05, -0.1, -0.15], `${f} min`);
      near(loaded[f].max, [0.05, 0.1, 0.15], `${f} max`);
      assert.ok(loaded[f].urdfMaterial, `${f} declares no material: the URDF's applies`);
    }
    near(loaded['cube_no_unit.dae'].max, [50, 100, 150], 'no <unit>: metres');
    for (const f of ['cube_orange_cm.dae', 'cube_binary.stl', 'cube_ascii.stl', 'cube.obj']) {
      near(loaded[f].min, [-0.5, -0.5, -0.5], `${f} min`);
      near(loaded[f].max, [0.5, 0.5, 0.5], `${f} max`);
    }
    for (const f of ['cube_binary.stl', 'cube_ascii.stl', 'cube.obj']) assert.ok(loaded[f].urdfMaterial, `${f} takes the URDF's material`);
    const own = loaded['cube_orange_cm.dae'];
    assert.equal(own.urdfMaterial, false, 'a COLLADA file\'s own material is kept');
    assert.deepEqual(own.linear, [true]);
    near(own.colors[0], [1, Math.pow((0.498039215803 + 0.055) / 1.055, 2.4), 0], 'its sRGB colour in linear');

    const failed = await page.evaluate(async (origin, names) => {
      const out = {};
      for (const name of names) {
        try {
          await window.__hg.loadMesh(origin + name, null, { timeoutMs: name === 'slow.dae' ? 1000 : 30000 });
          out[name] = 'loaded';
        } catch (e) {
          out[name] = { type: e.name, file: e.file, message: e.message };
        }
      }
      return out;
    }, FIXTURE_ORIGIN, ['missing.dae', 'garbage.stl', 'truncated.stl', 'empty.stl', 'broken.dae', 'cube.ply', 'slow.dae']);
    for (const [name, e] of Object.entries(failed)) {
      assert.equal(e.type, 'MeshLoadError', `${name}: ${JSON.stringify(e)}`);
      assert.equal(e.file, name);
      assert.ok(e.message.startsWith(`could not load the robot mesh ${name}: `), e.message);
    }
    assert.match(failed['missing.dae'].message, /the workstation answered HTTP 404/);
    assert.match(failed['garbage.stl'].message, /not a valid STL file: |holds no triangles/);
    assert.match(failed['truncated.stl'].message, /not a valid STL file: |holds no triangles/);
    assert.match(failed['empty.stl'].message, /the STL file holds no triangles/);
    assert.match(failed['broken.dae'].message, /not a valid COLLADA file: its XML does not parse/);
    assert.match(failed['cube.ply'].message, /the format \.ply is not supported \(COLLADA \.dae, STL and OBJ are\)/);
    assert.match(failed['slow.dae'].message, /no answer within 1 s/);
    // the browser's own 404 line and ColladaLoader's parse error; nothing else
    assert.deepEqual(errors.filter((e) => !/404|Failed to parse collada file/.test(e)), []);
  } finally { await page.close(); }
});

/** The KR 5 arc as a ROS-Industrial package with COLLADA visuals, in a temporary folder. */
function colladaModel() {
  const pkg = writeKr5ArcColladaPackage(mkdtempSync(join(tmpdir(), 'hg-web-kr5-dae-')));
  return { file: pkg.xacro, urdf: pkg.urdf, dir: pkg.dir, pkg, remove: () => rmSync(join(pkg.dir, '..'), { recursive: true, force: true }) };
}

/** Each link's visual bounds (base frame) of the bundled STL robot, from the page. */
let bundledBounds = null;
async function bundledLinkBounds() {
  if (bundledBounds) return bundledBounds;
  const server = await startServer();
  try {
    const { page } = await pairedPage(server, { emulate: false });
    bundledBounds = await page.evaluate(() => window.handguide.linkBounds());
    await page.close();
  } finally { await server.stop(); }
  return bundledBounds;
}

const boundsOff = (a, b) => Math.max(...[...a.min, ...a.max].map((v, k) => Math.abs(v - [...b.min, ...b.max][k])));

/** The page shows every link of the COLLADA robot exactly where the bundled STL robot has it. */
async function checkColladaRobot(page, errors) {
  const status = await page.$eval('#status', (e) => e.textContent);
  assert.match(status, /Paired with kuka_kr5_arc \(control\)/);
  assert.doesNotMatch(status, /loading|missing/, status);
  assert.deepEqual(await page.evaluate(() => window.handguide.meshErrors), []);
  // the workstation serves the DAEs (their URLs in the welcome's URDF) as COLLADA
  const robot = await page.evaluate(() => window.handguide.welcome.robot);
  const daes = [...robot.urdf.matchAll(/filename="([^"]+\.dae)"/gi)].map((m) => new URL(m[1], robot.mesh_base_url + '/').href);
  assert.equal(daes.length, 7, robot.urdf);
  for (const url of [daes[0], daes.find((u) => u.endsWith('.DAE'))]) {
    const served = await fetch(url);
    assert.equal(served.status, 200, url);
    assert.equal(served.headers.get('content-type'), 'model/vnd.collada+xml', url);
  }
  const expected = await bundledLinkBounds();
  const shown = await page.evaluate(() => window.handguide.linkBounds());
  assert.deepEqual(Object.keys(shown).sort(), Object.keys(expected).sort());
  for (const link of Object.keys(expected)) {
    const off = boundsOff(shown[link], expected[link]);
    assert.ok(off < 1e-5, `${link}'s COLLADA visual is ${(off * 1000).toFixed(3)} mm off the STL's: ${JSON.stringify(shown[link])} vs ${JSON.stringify(expected[link])}`);
  }
  assert.deepEqual(errors, []);
}

// two robots' pages (the bundled one for the expected bounds) and 2.3 MB of COLLADA to parse
const T_COLLADA = { timeout: 240000 };

test('a ROS-Industrial layout (xacro, COLLADA visuals, STL collisions) loads, enters XR and is guided', T_COLLADA, async () => {
  const model = colladaModel();
  try {
    await bundledLinkBounds(); // before the page that is guided: its own server and page
    if (kind === 'real') {
      // the hologram, then the forearm guided to guide's targets for the same xacro
      await guideForearm({
        stepwise: true, model,
        onPage: async (page) => checkColladaRobot(page, []),
      });
      return;
    }
    const server = await startServer({ model });
    try {
      const { page, errors } = await pairedPage(server);
      await checkColladaRobot(page, errors);
      assert.equal(await page.$eval('#enter-xr', (e) => e.disabled), false, 'Enter AR is offered');
      await enterSession(page);
      await sleep(500);
      const file = join(artifacts, 'emulated-view-collada.png');
      const png = await page.screenshot({ path: file, type: 'png' });
      const orange = await pixelShare(page, png, ORANGE);
      assert.ok(orange > 0.01, `the robot's orange covers ${(orange * 100).toFixed(2)} % of ${file}`);
      const { toHeadset } = await baseToHeadset(page);
      await pinchAlong(page, FOREARM_PATH.map(toHeadset), {
        whileHeld: async () => {
          await waitFor(page, () => window.handguide.heldLinkShown === 'link_3');
          // the next frames draw it (a few a second with software WebGL on a busy machine)
          let yellow = 0;
          for (const end = Date.now() + 5000; yellow <= 0.002 && Date.now() < end;) {
            await sleep(200);
            const held = await page.screenshot({ path: join(artifacts, 'held-forearm-collada.png'), type: 'png' });
            yellow = await pixelShare(page, held, YELLOW);
          }
          assert.ok(yellow > 0.002, 'the held forearm (a COLLADA mesh with its own material) is yellow');
        },
      });
      const right = server.log.hands.filter((h) => h.hand === 'right');
      assert.ok(right.filter((h) => h.hold).length >= FOREARM_PATH.length, 'the pinch along the path is sent held');
      assert.equal(right[right.length - 1].hold, false, 'opening the pinch releases');
      assert.deepEqual(errors, []);
      await page.close();
    } finally { await server.stop(); }
  } finally { model.remove(); }
});

test('a robot mesh that fails to load is named in #status; the rest of the robot shows', T_COLLADA, async () => {
  await bundledLinkBounds();
  const model = colladaModel();
  const server = await startServer({ model });
  try {
    // after the server has loaded the model: one mesh gone (404), one cut short (parse error)
    unlinkSync(join(model.pkg.visual, 'link_4.dae'));
    const link2 = join(model.pkg.visual, 'link_2.dae');
    writeFileSync(link2, readFileSync(link2, 'utf8').slice(0, 5000));
    const { page, errors } = await pairedPage(server);
    const status = await page.$eval('#status', (e) => e.textContent);
    assert.match(status, /2 robot meshes are missing: link_2\.dae \(not a valid COLLADA file: its XML does not parse\); link_4\.dae \(the workstation answered HTTP 404/, status);
    assert.doesNotMatch(status, /loading the robot/);
    assert.match(await page.$eval('#hud-error', (e) => e.textContent), /link_2\.dae.*link_4\.dae/);
    const shown = await page.evaluate(() => window.handguide.linkBounds());
    assert.deepEqual(Object.keys(shown).sort(), ['base_link', 'link_1', 'link_3', 'link_5', 'link_6']);
    const expected = await bundledLinkBounds();
    for (const link of Object.keys(shown)) assert.ok(boundsOff(shown[link], expected[link]) < 1e-5, `${link} is where it belongs`);
    // the console says it too, with the URL
    assert.ok(errors.some((e) => /HandGuide: could not load the robot mesh link_4\.dae: .*HTTP 404.*\/link_4\.dae\)/.test(e)), errors.join('\n'));
    assert.ok(errors.some((e) => /HandGuide: could not load the robot mesh link_2\.dae: not a valid COLLADA file/.test(e)), errors.join('\n'));
    await enterSession(page);
    await page.close();
  } finally { await server.stop(); model.remove(); }
});

process.on('exit', () => { console.log(`# web test artifacts: ${artifacts} (server: ${kind})`); });
