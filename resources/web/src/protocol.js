// Headset protocol, version 1: the client side (DESIGN.md "Headset protocol, version 1").
// One JSON object per text message; the spatial mesh may go as the binary HGM1 form.
// Every position and pose here is in the headset's WebXR world frame (right-handed, y up,
// metres); the workstation converts at its boundary.

export const PROTOCOL_VERSION = 1;

/** Close codes the workstation refuses with, and what the operator is told. */
export const REFUSALS = {
  4001: 'Refused: wrong or missing pairing token. Type the token shown at the workstation.',
  4002: 'Refused: the workstation does not speak protocol version 1 (update the page or the workstation).',
  4003: 'Refused: another headset controls the robot. Connect as observer to watch.',
  1009: 'Refused: a message was too large for the workstation.',
  1008: 'Refused: too many connections from this headset\'s address.',
};

/** The WebSocket URL of the server that served this page (same host and port). */
export function serverUrl(loc = window.location) {
  const scheme = loc.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${loc.host}/`;
}

/** The pairing token from a `#token=T` fragment, or null. */
export function tokenFromFragment(hash = window.location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  const t = params.get('token');
  return t && t.length > 0 ? t : null;
}

/** Encodes one mesh chunk as the binary HGM1 message (little-endian). */
export function encodeMeshBinary(id, vertices, indices) {
  const vertexCount = vertices.length / 3;
  const buffer = new ArrayBuffer(16 + vertices.length * 4 + indices.length * 4);
  const view = new DataView(buffer);
  view.setUint8(0, 0x48); // H
  view.setUint8(1, 0x47); // G
  view.setUint8(2, 0x4d); // M
  view.setUint8(3, 0x31); // 1
  view.setUint32(4, id, true);
  view.setUint32(8, vertexCount, true);
  view.setUint32(12, indices.length, true);
  let o = 16;
  for (let i = 0; i < vertices.length; ++i, o += 4) view.setFloat32(o, vertices[i], true);
  for (let i = 0; i < indices.length; ++i, o += 4) view.setUint32(o, indices[i], true);
  return buffer;
}

/**
 * One connection to the workstation. Events (via `on`): 'open', 'welcome', 'state',
 * 'registration', 'error', 'refused' ({code, reason, message}), 'closed' ({code, reason}).
 */
export class HeadsetClient {
  constructor({ url, token, role = 'control', device = navigator.userAgent }) {
    this.url = url;
    this.token = token;
    this.role = role;
    this.device = device;
    this.ws = null;
    this.welcome = null;
    this.listeners = new Map();
    this.closedByUs = false;
  }

  on(type, fn) {
    if (!this.listeners.has(type)) this.listeners.set(type, []);
    this.listeners.get(type).push(fn);
  }

  emit(type, payload) {
    for (const fn of this.listeners.get(type) ?? []) fn(payload);
  }

  get open() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN;
  }

  connect() {
    this.closedByUs = false;
    const ws = new WebSocket(this.url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.addEventListener('open', () => {
      ws.send(JSON.stringify({
        type: 'hello', protocol: PROTOCOL_VERSION, token: this.token, device: this.device,
        role: this.role,
      }));
      this.emit('open', {});
    });
    ws.addEventListener('message', (ev) => {
      if (typeof ev.data !== 'string') return; // the server sends text only
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch {
        this.emit('error', { code: 'bad_json', message: 'the workstation sent a message that is not JSON' });
        return;
      }
      if (msg.type === 'welcome') this.welcome = msg;
      if (['welcome', 'state', 'registration', 'error'].includes(msg.type)) this.emit(msg.type, msg);
    });
    ws.addEventListener('close', (ev) => {
      if (this.ws === ws) this.ws = null;
      const message = REFUSALS[ev.code];
      if (message) this.emit('refused', { code: ev.code, reason: ev.reason, message });
      this.emit('closed', { code: ev.code, reason: ev.reason, byUs: this.closedByUs });
    });
  }

  close() {
    this.closedByUs = true;
    if (this.ws) this.ws.close(1000, 'page closed');
  }

  send(msg) {
    if (!this.open) return false;
    this.ws.send(JSON.stringify(msg));
    return true;
  }

  sendBinary(buffer) {
    if (!this.open) return false;
    this.ws.send(buffer);
    return true;
  }

  /** Resolves once the socket's send buffer has drained below `bytes`. */
  async drained(bytes = 1 << 20) {
    while (this.open && this.ws.bufferedAmount > bytes) {
      await new Promise((r) => setTimeout(r, 10));
    }
  }

  hand(t, hand, tracked, hold, p, joints) {
    const msg = { type: 'hand', t, hand, tracked, hold, p };
    if (joints) msg.joints = joints;
    return this.send(msg);
  }

  head(t, pose) { return this.send({ type: 'head', t, pose }); }
  seed(pose) { return this.send({ type: 'seed', pose }); }
  mode(mode) { return this.send({ type: 'mode', mode }); }
  drag(t, hold, pose) { return this.send({ type: 'drag', t, hold, pose }); }
  /** Ends an upload; `purpose` 'drift' marks a drift check's re-upload (PROTOCOL.md, Drift checks). */
  meshDone(purpose = null) { return this.send(purpose ? { type: 'mesh_done', purpose } : { type: 'mesh_done' }); }
  register() { return this.send({ type: 'register' }); }
  acceptRegistration() { return this.send({ type: 'accept_registration' }); }
  stop() { return this.send({ type: 'stop' }); }
  /** The headset's world frame moved under it (a reference-space reset, tracking lost). */
  worldReset() { return this.send({ type: 'world_reset' }); }
}
