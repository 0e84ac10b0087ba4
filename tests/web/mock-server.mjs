// A stand-in for `handguide-cli serve --headset`: the server side of protocol v1, enough for the
// page tests (pairing and its refusals, welcome with the bundled KR 5 and its meshes, state at
// 50 Hz, the mesh upload and a registration that reports the pose it was configured with).
// It does not guide: the tests that compare joints with `guide` need the real server.
//   node mock-server.mjs --port P --token T [--world-base-pose JSON] [--truth-pose JSON]
import { createServer } from 'node:http';
import { readFileSync, statSync } from 'node:fs';
import { extname, join, normalize } from 'node:path';
import { timingSafeEqual } from 'node:crypto';
import { distDir, robotDir, urdfPath, requireWeb } from './paths.mjs';

const { WebSocketServer } = requireWeb('ws');

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.css': 'text/css',
  '.map': 'application/json', '.stl': 'model/stl', '.txt': 'text/plain', '.json': 'application/json',
  '.dae': 'model/vnd.collada+xml', '.obj': 'model/obj',
};

function sendFile(res, root, rel) {
  const path = normalize(join(root, rel));
  if (!path.startsWith(root)) { res.writeHead(403).end(); return; }
  try {
    if (!statSync(path).isFile()) throw new Error('not a file');
    res.writeHead(200, { 'content-type': TYPES[extname(path).toLowerCase()] ?? 'application/octet-stream' });
    res.end(readFileSync(path));
  } catch {
    res.writeHead(404).end('not found');
  }
}

function robotDescription(origin, model) {
  const urdf = readFileSync(model.urdf, 'utf8');
  const name = /<robot\s+name="([^"]+)"/.exec(urdf)[1];
  const joints = [];
  const re = /<joint\s+name="([^"]+)"\s+type="(revolute|prismatic|continuous)"[\s\S]*?<\/joint>/g;
  for (let m; (m = re.exec(urdf));) {
    const limit = /<limit[^>]*lower="([^"]+)"[^>]*upper="([^"]+)"/.exec(m[0]);
    joints.push({ name: m[1], lower: limit ? Number(limit[1]) : -Math.PI, upper: limit ? Number(limit[2]) : Math.PI });
  }
  const meshBase = `${origin}/robot/meshes`;
  return {
    name, joints, mesh_base_url: meshBase,
    urdf: urdf.replace(/package:\/\/kuka_kr5_support\/meshes\//g, `${meshBase}/`),
  };
}

function decodeMesh(buf) {
  if (buf.length < 16 || buf.toString('latin1', 0, 4) !== 'HGM1') return null;
  const id = buf.readUInt32LE(4);
  const nv = buf.readUInt32LE(8);
  const ni = buf.readUInt32LE(12);
  if (buf.length !== 16 + nv * 12 + ni * 4) return null;
  const vertices = [];
  for (let i = 0; i < nv * 3; ++i) vertices.push(buf.readFloatLE(16 + 4 * i));
  const indices = [];
  for (let i = 0; i < ni; ++i) indices.push(buf.readUInt32LE(16 + nv * 12 + 4 * i));
  return { id, vertices, indices };
}

/** `model`: {urdf: the expanded URDF to send, dir: the package folder its meshes are served from}. */
export function startMock({ port = 0, token, worldBasePose = null, truthPose = null, q0, model = { urdf: urdfPath, dir: robotDir } }) {
  const log = { events: [], hands: [], heads: 0, meshes: [], seeds: [], modes: [], drags: [], stops: 0, closes: [] };
  const clients = new Set();
  let controller = null;
  let mode = 'push_pull';
  let registration = null;
  let q = q0.slice();
  const sessions = new Map();
  const server = createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (url.pathname === '/__mock/log') {
      res.writeHead(200, { 'content-type': 'application/json' });
      res.end(JSON.stringify(log));
      return;
    }
    if (url.pathname.startsWith('/robot/meshes/')) { sendFile(res, model.dir, decodeURIComponent(url.pathname.slice(7))); return; }
    sendFile(res, distDir, url.pathname === '/' ? 'index.html' : url.pathname.slice(1));
  });
  const wss = new WebSocketServer({ server, maxPayload: 16 << 20 });
  const t0 = Date.now();
  const now = () => (Date.now() - t0) / 1000;
  const ev = (type, extra = {}) => log.events.push({ type, at: now(), ...extra });

  wss.on('connection', (ws, req) => {
    const origin = `http://${req.headers.host}`;
    let session = null;
    ws.on('message', (data, isBinary) => {
      if (!session) {
        let hello;
        try { hello = JSON.parse(data.toString()); } catch { ws.close(4001, 'hello expected'); return; }
        const a = Buffer.from(String(hello.token ?? ''));
        const b = Buffer.from(token);
        if (hello.type !== 'hello' || a.length !== b.length || !timingSafeEqual(a, b)) {
          ev('refused', { code: 4001 });
          ws.close(4001, 'wrong or missing token');
          return;
        }
        if (hello.protocol !== 1) { ws.close(4002, 'unsupported protocol version'); return; }
        const role = hello.role === 'observe' ? 'observe' : 'control';
        if (role === 'control' && controller) { ws.close(4003, 'another headset controls'); return; }
        session = { role, holding: false };
        if (role === 'control') controller = ws;
        sessions.set(ws, session);
        clients.add(ws);
        ev('hello', { role, device: hello.device });
        ws.send(JSON.stringify({
          type: 'welcome', protocol: 1, role, robot: robotDescription(origin, model), T_world_base: worldBasePose,
        }));
        return;
      }
      if (isBinary) {
        const mesh = decodeMesh(data);
        if (!mesh) { ws.send(JSON.stringify({ type: 'error', code: 'bad_mesh', message: 'malformed HGM1 mesh' })); return; }
        log.meshes.push(mesh);
        ev('mesh', { id: mesh.id, vertices: mesh.vertices.length / 3, indices: mesh.indices.length });
        return;
      }
      let msg;
      try { msg = JSON.parse(data.toString()); } catch {
        ws.send(JSON.stringify({ type: 'error', code: 'bad_json', message: 'not JSON' }));
        return;
      }
      const control = session.role === 'control';
      switch (msg.type) {
        case 'hand':
          log.hands.push({ ...msg, at: now() });
          if (control) session.holding = msg.hold === true;
          break;
        case 'head': log.heads++; break;
        case 'seed': log.seeds.push(msg.pose); ev('seed'); break;
        case 'mode': if (control) { mode = msg.mode; log.modes.push(msg.mode); } break;
        case 'drag': log.drags.push(msg); break;
        case 'stop': log.stops++; session.holding = false; ev('stop'); break;
        case 'mesh': log.meshes.push(msg); ev('mesh', { id: msg.id }); break;
        case 'mesh_done': ev('mesh_done', { purpose: msg.purpose ?? null }); break;
        case 'register':
          ev('register');
          registration = { type: 'registration', status: 'running', progress: 0.5 };
          ws.send(JSON.stringify(registration));
          setTimeout(() => {
            registration = {
              type: 'registration', status: 'done', progress: 1, T_world_base: truthPose,
              rms_mm: 4.2, fitness: 0.87, gate: 'accepted',
            };
            if (ws.readyState === 1) ws.send(JSON.stringify(registration));
          }, 200);
          break;
        case 'accept_registration':
          ev('accept_registration');
          if (registration?.status === 'done') {
            registration = { ...registration, status: 'accepted' };
            for (const c of clients) c.send(JSON.stringify(registration));
          }
          break;
        default:
          ws.send(JSON.stringify({ type: 'error', code: 'unknown_type', message: `unknown message type ${msg.type}` }));
      }
    });
    ws.on('close', (code) => {
      clients.delete(ws);
      sessions.delete(ws);
      if (session) ev('close', { code, role: session.role });
      if (controller === ws) controller = null;
    });
  });

  const timer = setInterval(() => {
    const holding = controller ? sessions.get(controller)?.holding === true : false;
    const state = JSON.stringify({
      type: 'state', t: now(), q, q_cmd: q, held_link: holding ? 'link_3' : null, mode,
      motion: holding ? 'moving' : 'idle', robot_link: 'connected', controller: controller ? 'headset 1' : null,
      tcp_speed_mps: 0, tcp_cap_mps: 0.25, referenced: worldBasePose !== null || registration?.status === 'accepted',
    });
    for (const c of clients) if (c.readyState === 1) c.send(state);
  }, 20);
  return new Promise((resolve) => {
    server.listen(port, '127.0.0.1', () => {
      resolve({
        port: server.address().port,
        log,
        setJoints(v) { q = v.slice(); },
        close: () => new Promise((r) => { clearInterval(timer); for (const c of wss.clients) c.terminate(); wss.close(); server.close(r); }),
      });
    });
  });
}
