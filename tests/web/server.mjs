// The one place that starts the server the page talks to.
//   HG_CLI=/path/to/handguide-cli  → the real `handguide-cli serve --headset` (sim robot, or a
//                                    real robot link: RSI to `handguide-cli rsi-sim`)
//   otherwise                      → mock-server.mjs (protocol only; it does not guide)
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { get as httpsGet } from 'node:https';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { startMock } from './mock-server.mjs';
import { distDir, robotDir, srdfPath, urdfPath, requireWeb } from './paths.mjs';
import { fromPose, invert, mul, toPose, T_headset_world, worldBase } from './geometry.mjs';

const WebSocket = requireWeb('ws');

export const cli = process.env.HG_CLI || null;
export const kind = cli ? 'real' : 'mock';

/**
 * The real server's hand watchdog for these tests (`serve --hand-timeout`, default 0.1 s).
 * Headless Chromium with software WebGL draws the emulated headset at 4–10 frames a second on a
 * busy 2-core machine (a headset: 72–120), so frames come further apart than 100 ms and the
 * default would stop each hold as tracking lost. The tests of stopping use release, stop and a
 * closed connection, which do not depend on it.
 */
export const HAND_TIMEOUT_S = 0.5;
/** The same with a real robot link (`rsi:`), where serve takes at most 0.2 s. */
export const REAL_ROBOT_HAND_TIMEOUT_S = 0.2;

/**
 * The bundled robot's named pose `name` from its SRDF (`<group_state>`), in the order its joints
 * are listed there (base to tip, as the URDF's chain), radians.
 */
export function srdfPose(name, file = srdfPath) {
  const text = readFileSync(file, 'utf8');
  const state = text.match(new RegExp(`<group_state\\s+name="${name}"[^>]*>([\\s\\S]*?)</group_state>`));
  if (!state) throw new Error(`${file}: no group_state named "${name}"`);
  return [...state[1].matchAll(/<joint\s+name="[^"]+"\s+value="([^"]+)"/g)].map((m) => Number(m[1]));
}

/** The KUKA home pose, as the app's Home button and `rsi-sim` read it. */
export const HOME = srdfPose('home');

/** The robot base 1.4 m in front of the headset origin, its front facing the operator. */
export const WORLD_BASE = { x: 0, y: 1.4, z: 0, yaw: -90 };
export const T_world_base = worldBase(WORLD_BASE.x, WORLD_BASE.y, WORLD_BASE.z, WORLD_BASE.yaw);
export const T_headset_base = mul(T_headset_world, T_world_base);

async function freePort() {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
  });
}

// The workstation's certificate is self-signed: the tests compare its fingerprint instead.
const getStatus = (url) => (url.startsWith('https:')
  ? new Promise((resolve, reject) => {
    httpsGet(url, { rejectUnauthorized: false }, (r) => { r.resume(); resolve(r.statusCode); }).on('error', reject);
  })
  : fetch(url).then((r) => r.status));

async function waitHttp(url, child, deadlineMs = 20000) {
  const end = Date.now() + deadlineMs;
  for (;;) {
    if (child && child.exitCode !== null) throw new Error(`the server exited with ${child.exitCode}`);
    try {
      if ((await getStatus(url)) === 200) return;
    } catch { /* not up yet */ }
    if (Date.now() > end) throw new Error(`the server did not answer at ${url}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

/** The bundled KR 5 arc: `file` is served by the real server, `urdf` and `dir` by the mock. */
export const BUNDLED_MODEL = { file: urdfPath, urdf: urdfPath, dir: robotDir };

/**
 * Starts a server. `placed`: give it T_world_base (`--world-base`), else it starts unplaced.
 * `robot`: 'sim' (the simulated KR 5), or 'rsi' (real server only: a real robot link over RSI
 * to `handguide-cli rsi-sim`, so headset input needs an accepted or manual placement).
 * `model`: {file (the real server's MODEL), urdf (the mock's expanded URDF), dir (the package
 * folder whose meshes/ the mock serves)}, the bundled KR 5 arc by default.
 * Returns {kind, url, token, T_headset_base, log (mock only), stderr (real only), stop()}.
 */
export async function startServer({ placed = true, truth = T_headset_base, tls = false, model = BUNDLED_MODEL, robot = 'sim' } = {}) {
  const token = 'hg-test-' + Math.random().toString(36).slice(2);
  if (kind === 'mock') {
    if (tls) throw new Error('the mock server speaks no TLS');
    if (robot !== 'sim') throw new Error('the mock server has no robot link');
    const mock = await startMock({
      token, q0: HOME, worldBasePose: placed ? toPose(T_headset_base) : null, truthPose: toPose(truth), model,
    });
    return {
      kind, token, T_headset_base, url: `http://127.0.0.1:${mock.port}/`, log: mock.log,
      stop: () => mock.close(),
    };
  }
  const dir = mkdtempSync(join(tmpdir(), 'hg-web-'));
  const tokenFile = join(dir, 'token');
  writeFileSync(tokenFile, token + '\n', { mode: 0o600 });
  const port = await freePort();
  const rsiPort = robot === 'rsi' ? await freePort() : null;
  const args = ['serve', model.file, '--robot', rsiPort ? `rsi:127.0.0.1:${rsiPort}` : 'sim',
    '--headset', `127.0.0.1:${port}`, '--token-file', tokenFile, '--web-root', distDir,
    '--hand-timeout', String(rsiPort ? REAL_ROBOT_HAND_TIMEOUT_S : HAND_TIMEOUT_S)];
  if (!rsiPort) args.push('--joints', HOME.join(','));
  if (placed) args.push('--world-base', `${WORLD_BASE.x},${WORLD_BASE.y},${WORLD_BASE.z},${WORLD_BASE.yaw}`);
  if (tls) args.push('--tls', 'on', '--tls-dir', join(dir, 'tls'));
  const child = spawn(cli, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let controller = null; // rsi-sim: the KUKA controller, at home
  const killOnExit = () => { child.kill('SIGKILL'); controller?.kill('SIGKILL'); };
  process.once('exit', killOnExit);
  let stderr = '';
  child.stderr.on('data', (d) => { stderr += d; });
  child.stdout.on('data', () => {});
  const url = `${tls ? 'https' : 'http'}://127.0.0.1:${port}/`;
  try {
    await waitHttp(url, child);
  } catch (e) {
    child.kill('SIGKILL');
    throw new Error(`${e.message}: ${stderr.trim()}`);
  }
  if (rsiPort) {
    controller = spawn(cli, ['rsi-sim', model.file, '--connect', `127.0.0.1:${rsiPort}`, '--duration', '0'], { stdio: 'ignore' });
  }
  return {
    kind, token, T_headset_base, url, log: null,
    get stderr() { return stderr; },
    /** The certificate fingerprint that `serve` printed (TLS only). */
    get fingerprint() { return /SHA-256 ([0-9A-F:]{95})/.exec(stderr)?.[1] ?? null; },
    stop: () => new Promise((resolve) => {
      process.off('exit', killOnExit);
      controller?.kill('SIGTERM');
      if (child.exitCode !== null || child.signalCode !== null) { rmSync(dir, { recursive: true, force: true }); resolve(); return; }
      child.once('exit', () => { rmSync(dir, { recursive: true, force: true }); resolve(); });
      child.kill('SIGTERM');
    }),
  };
}

/** A protocol-v1 observer: records every `state` with its arrival time (ms). */
export async function observe(server) {
  const ws = new WebSocket(server.url.replace(/^http/, 'ws'), { rejectUnauthorized: false });
  const states = [];
  let welcome = null;
  await new Promise((resolve, reject) => {
    ws.on('open', () => ws.send(JSON.stringify({ type: 'hello', protocol: 1, token: server.token, device: 'test observer', role: 'observe' })));
    ws.on('message', (d, binary) => {
      if (binary) return;
      const m = JSON.parse(d.toString());
      if (m.type === 'welcome') { welcome = m; resolve(); }
      if (m.type === 'state') states.push({ at: Date.now(), ...m });
    });
    ws.on('error', (e) => { ws.terminate(); reject(new Error(`observer: ${e.message}`)); });
    ws.on('close', (code) => reject(new Error(`observer closed with ${code}`)));
  });
  return {
    states, welcome,
    last: () => states[states.length - 1],
    close: () => ws.close(),
  };
}

/** Headset-world point → base frame, with the pose the server placed the robot at. */
export const headsetToBase = (T_hb) => invert(T_hb);
export { fromPose };
