// HandGuide's WebXR headset client: pairs with the workstation (protocol v1), shows the robot
// as a hologram, sends hands, head, seed and spatial mesh, and runs registration.
import * as THREE from 'three';
import { HeadsetClient, serverUrl, tokenFromFragment, encodeMeshBinary } from './protocol.js';
import { poseFromMatrix, poseFromTransform, matrixFromPose, vec } from './frames.js';
import { HandReader } from './hands.js';
import { loadHologram } from './robot.js';
import { Panel } from './panel.js';
import { registrationSummary as summarize, fmt } from './summary.js';
import { DriftWatch, MeshIds } from './drift.js';

const TOKEN_KEY = 'handguide.token';
const HAND_PERIOD_S = 1 / 60; // at most 60 hand messages a second per hand
const HEAD_PERIOD_S = 0.1;
const MESH_CHUNK_TRIANGLES = 8192;
const RECONNECT_MS = 2000;

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('status'), fingerprint: $('fingerprint'), pair: $('pair'), token: $('token'),
  observe: $('observe'), enterXr: $('enter-xr'), stop: $('stop'), modePush: $('mode-push'),
  modeDrag: $('mode-drag'), register: $('register'), accept: $('accept'), canvas: $('view'),
  hudLink: $('hud-link'), hudMotion: $('hud-motion'), hudHeld: $('hud-held'), hudSpeed: $('hud-speed'),
  hudRegistration: $('hud-registration'), hudError: $('hud-error'),
};

const app = {
  client: null,
  welcome: null,
  state: null,
  registration: null,
  hologram: null,
  robotReady: false,
  robotError: null, // the robot could not be built at all (its URDF)
  placement: null, // T_world_base in the WebXR world (Matrix4), from welcome or an accepted registration
  placementSource: 'none',
  preview: null, // a registration result that waits for Accept
  mode: 'push_pull',
  modeSetAt: -Infinity,
  refused: null,
  lastError: null,
  tcpSpeed: 0,
  tcpPrev: null,
  uploading: null,
  sent: { hand: 0, head: 0, mesh: 0, seed: 0, drag: 0, drift: 0 },
  session: null,
  role: 'control',
};
// Read-only view for diagnostics and the page tests.
window.handguide = {
  get welcome() { return app.welcome; },
  get state() { return app.state; },
  get registration() { return app.registration; },
  get robotReady() { return app.robotReady; },
  /** The robot meshes that failed to load: [{file, url, reason, message}]. */
  get meshErrors() { return app.hologram?.meshErrors ?? []; },
  /** Each link's visual bounds in the robot base frame (Hologram.visualBounds), or null. */
  linkBounds() { return app.hologram?.visualBounds() ?? null; },
  get sent() { return { ...app.sent }; },
  /** Frames drawn and the milliseconds the page spent in them. */
  get frames() { return { ...frameStats }; },
  get inSession() { return app.session !== null; },
  get mode() { return app.mode; },
  /** The tool's pose in the WebXR world, from the hologram. */
  get toolPose() { return app.hologram ? poseFromMatrix(toolWorld()) : null; },
  /** The link the hologram shows held (yellow), or null. */
  get heldLinkShown() { return app.hologram?.heldLink ?? null; },
  get placementSource() { return app.placementSource; },
  /** The seed cube's pose (WebXR world), or null before a session placed it. */
  get seed() { return seed.userData.placed ? seedPose() : null; },
  /** The world position of an in-headset panel button ('stop', 'mode', 'register', 'accept'). */
  buttonCenter(id) {
    const b = panel?.buttons.find((x) => x.id === id);
    return b ? vec(b.mesh.getWorldPosition(new THREE.Vector3())) : null;
  },
};

// ---------------------------------------------------------------------------------------------
// Status line
function setStatus(text, state) {
  ui.status.textContent = text;
  ui.status.dataset.state = state;
}

function describeConnection() {
  if (app.refused) return;
  if (!app.welcome) return;
  const parts = [`Paired with ${app.welcome.robot?.name ?? 'the workstation'} (${app.welcome.role ?? app.role})`];
  if (app.state?.robot_link) parts.push(`robot link: ${app.state.robot_link}`);
  parts.push(`registration: ${registrationSummary()}`);
  if (app.robotError) parts.push(app.robotError);
  else if (!app.robotReady) parts.push('loading the robot…');
  else if (app.hologram?.meshErrors.length) parts.push(meshErrorText(app.hologram.meshErrors));
  setStatus(parts.join(' · '), 'paired');
}

function meshErrorText(errors) {
  const list = errors.map((e) => `${e.file} (${e.reason})`).join('; ');
  return `${errors.length === 1 ? 'a robot mesh is' : `${errors.length} robot meshes are`} missing: ${list}`;
}

function registrationSummary() {
  return summarize({
    registration: app.registration, state: app.state, uploading: app.uploading,
    placedByWelcome: app.placementSource === 'welcome',
  });
}

function gatePassed(gate) {
  if (gate === undefined || gate === null) return true;
  if (typeof gate === 'boolean') return gate;
  if (typeof gate === 'string') return !/fail|reject/i.test(gate);
  const v = gate.passed ?? gate.ok ?? gate.accepted ?? gate.verdict;
  return typeof v === 'boolean' ? v : !/fail|reject/i.test(String(v));
}

function updateHud() {
  const s = app.state;
  ui.hudLink.textContent = s?.robot_link ?? '–';
  ui.hudMotion.textContent = (s?.motion ?? '–') + (s?.stop_reason ? ` (${s.stop_reason.replace(/_/g, ' ')})` : '');
  ui.hudHeld.textContent = s?.held_link ?? 'none';
  const cap = s?.tcp_cap_mps;
  const speed = Number.isFinite(s?.tcp_speed_mps) ? s.tcp_speed_mps : app.tcpSpeed;
  ui.hudSpeed.textContent = `${fmt(speed, 3)} m/s` + (Number.isFinite(cap) ? ` of ${fmt(cap, 3)} m/s cap` : '');
  ui.hudRegistration.textContent = registrationSummary();
  ui.hudError.textContent = app.lastError ?? 'none';
  const control = app.client?.open && app.welcome && (app.welcome.role ?? app.role) === 'control';
  ui.stop.disabled = !app.client?.open;
  ui.modePush.disabled = ui.modeDrag.disabled = !control;
  ui.modePush.setAttribute('aria-pressed', String(app.mode === 'push_pull'));
  ui.modeDrag.setAttribute('aria-pressed', String(app.mode === 'drag'));
  ui.register.disabled = !control || !app.session || app.uploading !== null;
  ui.accept.disabled = !control || app.registration?.status !== 'done' || !gatePassed(app.registration?.gate);
  if (panel) {
    panel.setHud([
      `${app.welcome?.robot?.name ?? 'robot'} · link ${s?.robot_link ?? '–'} · ${ui.hudMotion.textContent}`,
      `held ${s?.held_link ?? 'none'} · mode ${app.mode === 'drag' ? 'drag' : 'push/pull'}` +
        (s?.controller !== undefined ? ` · controller ${s.controller ?? 'none'}` : ''),
      `TCP ${fmt(speed, 3)} m/s` + (Number.isFinite(cap) ? ` / cap ${fmt(cap, 3)} m/s` : ''),
      `registration: ${registrationSummary()}`,
      app.refused ?? (app.lastError ? `error: ${app.lastError}` : (app.client?.open ? 'connected' : 'not connected')),
    ]);
    panel.setEnabled('register', !ui.register.disabled);
    panel.setEnabled('accept', !ui.accept.disabled);
    panel.setEnabled('mode', !!control, app.mode === 'drag' ? 'Mode: DRAG' : 'Mode: PUSH/PULL');
  }
  describeConnection();
}

// ---------------------------------------------------------------------------------------------
// Connection
function connect(token) {
  app.refused = null;
  app.lastError = null;
  const client = new HeadsetClient({ url: serverUrl(), token, role: app.role });
  app.client = client;
  setStatus(`Connecting to ${serverUrl()}…`, 'connecting');
  client.on('welcome', async (msg) => {
    app.welcome = msg;
    localStorage.setItem(TOKEN_KEY, token);
    ui.pair.hidden = true;
    const placed = matrixFromPose(msg.T_world_base);
    if (placed) setPlacement(placed, 'welcome');
    showFingerprint(msg);
    updateHud();
    if (!app.hologram) {
      app.robotError = null;
      try {
        const hologram = await loadHologram(msg);
        app.hologram = hologram;
        scene.add(hologram.root);
        applyPlacement();
        if (app.state) hologram.applyState(app.state);
        app.robotReady = true;
        ui.enterXr.disabled = !xrMode;
        // the rest of the robot shows; the status line and the HUD name what is missing
        if (hologram.meshErrors.length) app.lastError = meshErrorText(hologram.meshErrors);
      } catch (e) {
        app.robotError = `the robot could not be built: ${e.message}`;
        app.lastError = app.robotError;
        console.error(`HandGuide: ${app.robotError}`);
      }
    }
    updateHud();
  });
  client.on('state', (msg) => {
    app.state = msg;
    if (app.hologram) {
      app.hologram.applyState(msg);
      trackTcpSpeed(msg.t);
    }
    // the workstation's mode wins, except just after the operator switched it here
    if (msg.mode && msg.mode !== app.mode && now() > app.modeSetAt + 0.5) app.mode = msg.mode;
    updateHudThrottled();
  });
  client.on('registration', (msg) => {
    const previous = app.registration;
    app.registration = msg;
    // `accepted` may repeat the pose or leave it out: then it is the one that was done
    const m = matrixFromPose(msg.T_world_base) ?? (msg.status === 'accepted' ? matrixFromPose(previous?.T_world_base) : null);
    // the next state will say so too; until then the summary must not read the older placement
    if ((msg.status === 'accepted' || msg.status === 'stale') && app.state) app.state = { ...app.state, placement: msg.status };
    if (msg.status === 'accepted') driftWatch.accepted(now());
    if (msg.status === 'accepted' && m) setPlacement(m, 'registration');
    else if (msg.status === 'done' && m) setPreview(m);
    else if (msg.status === 'rejected') setPreview(null);
    updateHud();
  });
  client.on('error', (msg) => {
    app.lastError = `${msg.code ?? 'error'}: ${msg.message ?? ''}`;
    updateHud();
  });
  client.on('refused', ({ message }) => {
    app.refused = message;
    setStatus(message, 'refused');
    if (app.client === client) {
      ui.pair.hidden = false;
      if (!/token/.test(message)) ui.token.value = token; // only the role or the version was wrong
      if (!/observer/.test(message)) localStorage.removeItem(TOKEN_KEY);
    }
  });
  client.on('closed', ({ code, byUs }) => {
    updateHud();
    if (app.refused || byUs || app.client !== client) {
      if (app.refused) setStatus(app.refused, 'refused');
      return;
    }
    setStatus(`Connection to the workstation lost (code ${code}); reconnecting…`, 'closed');
    setTimeout(() => { if (app.client === client && !app.refused) connect(token); }, RECONNECT_MS);
  });
  client.connect();
}

/** Shows the workstation certificate's SHA-256 fingerprint (`welcome.fingerprint`) over HTTPS. */
function showFingerprint(welcome) {
  if (window.location.protocol !== 'https:' || !welcome.fingerprint) return;
  ui.fingerprint.textContent = `Workstation certificate SHA-256: ${welcome.fingerprint} — compare it with the one the workstation shows.`;
  ui.fingerprint.hidden = false;
}

let hudTimer = null;
function updateHudThrottled() {
  if (hudTimer) return;
  hudTimer = setTimeout(() => { hudTimer = null; updateHud(); }, 100);
}

function trackTcpSpeed(t) {
  // TCP speed in the base frame, from consecutive measured states
  const robot = app.hologram.robot;
  robot.updateMatrixWorld(true);
  const inv = new THREE.Matrix4().copy(robot.matrixWorld).invert();
  const p = app.hologram.tcpLink.getWorldPosition(new THREE.Vector3()).applyMatrix4(inv);
  if (app.tcpPrev && Number.isFinite(t) && t > app.tcpPrev.t) {
    const v = p.distanceTo(app.tcpPrev.p) / (t - app.tcpPrev.t);
    app.tcpSpeed = 0.7 * app.tcpSpeed + 0.3 * v;
  }
  app.tcpPrev = { t, p };
}

// ---------------------------------------------------------------------------------------------
// Scene
const renderer = new THREE.WebGLRenderer({ canvas: ui.canvas, antialias: true, alpha: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
renderer.xr.enabled = true;
renderer.xr.setReferenceSpaceType('local-floor');
const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 0.9);
sun.position.set(2, 4, 3);
scene.add(sun);
const camera = new THREE.PerspectiveCamera(50, 1, 0.05, 50);
camera.position.set(1.6, 1.3, 2.2);
camera.lookAt(0, 0.6, 0);

// Z-up base coordinates shown upright in the y-up page preview before any placement
const Z_UP_TO_Y_UP = new THREE.Matrix4().makeRotationX(-Math.PI / 2);
// The seed cube's frame (y up, z out of the robot's front) in base axes: base x = cube z,
// base y = cube x, base z = cube y.
const SEED_TO_BASE = new THREE.Matrix4().makeBasis(
  new THREE.Vector3(0, 0, 1), new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0));

function setPlacement(m, source) {
  app.placement = m.clone();
  app.placementSource = source;
  app.preview = null;
  if (source === 'registration') seed.visible = false;
  applyPlacement();
}

/** A registration result not accepted yet: the hologram shows it until Accept or a new run. */
function setPreview(m) {
  app.preview = m ? m.clone() : null;
  applyPlacement();
}

function applyPlacement() {
  if (!app.hologram) return;
  if (app.preview && app.placementSource !== 'registration') app.hologram.place(app.preview);
  else if (app.placement) app.hologram.place(app.placement);
  else if (app.session) app.hologram.place(new THREE.Matrix4().multiplyMatrices(seed.matrixWorld, SEED_TO_BASE));
  else app.hologram.place(Z_UP_TO_Y_UP);
}

// Seed cube: pinch-dragged near the robot base, its z axis (blue) out of the robot's front.
const seed = new THREE.Group();
seed.name = 'seed';
{
  const cube = new THREE.Mesh(new THREE.BoxGeometry(0.12, 0.12, 0.12),
    new THREE.MeshStandardMaterial({ color: 0x3a7bd5, transparent: true, opacity: 0.6 }));
  seed.add(cube);
  seed.add(new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.25, 0x2060ff, 0.06, 0.04));
  seed.add(new THREE.ArrowHelper(new THREE.Vector3(0, 1, 0), new THREE.Vector3(), 0.15, 0x20c040, 0.04, 0.03));
  seed.visible = false;
  scene.add(seed);
}

// End-effector drag sphere, at the TCP in drag mode.
const dragSphere = new THREE.Mesh(new THREE.SphereGeometry(0.05, 24, 16),
  new THREE.MeshStandardMaterial({ color: 0x20c0ff, transparent: true, opacity: 0.5 }));
dragSphere.visible = false;
scene.add(dragSphere);

let panel = null;

function resize() {
  const w = ui.canvas.clientWidth || 640;
  const h = ui.canvas.clientHeight || 360;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

// ---------------------------------------------------------------------------------------------
// Immersive session
let xrMode = null;
async function detectXr() {
  if (!navigator.xr) {
    ui.enterXr.title = 'This browser has no WebXR (it needs a headset browser over HTTPS).';
    return;
  }
  if (await navigator.xr.isSessionSupported('immersive-ar').catch(() => false)) xrMode = 'immersive-ar';
  else if (await navigator.xr.isSessionSupported('immersive-vr').catch(() => false)) xrMode = 'immersive-vr';
  ui.enterXr.textContent = xrMode === 'immersive-vr' ? 'Enter VR' : 'Enter AR';
  ui.enterXr.disabled = !xrMode || !app.robotReady;
}

const readers = { left: new HandReader('left'), right: new HandReader('right') };
const handState = {
  left: { capture: null, pinching: false, lastSent: -1, lastDrag: -1, lastHold: false, lastTracked: false, grabOffset: null, grabYaw: 0 },
  right: { capture: null, pinching: false, lastSent: -1, lastDrag: -1, lastHold: false, lastTracked: false, grabOffset: null, grabYaw: 0 },
};
let lastHeadSent = -1;
let panelPlaced = false;
let meshRequest = null; // set by Register: the next frame snapshots the detected meshes
const meshIds = new MeshIds();
const driftWatch = new DriftWatch();
let driftUploading = false;

async function enterXr() {
  if (app.session || !xrMode) return;
  const session = await navigator.xr.requestSession(xrMode, {
    optionalFeatures: ['local-floor', 'hand-tracking', 'mesh-detection', 'plane-detection'],
  });
  app.session = session;
  session.addEventListener('end', onSessionEnd);
  session.addEventListener('inputsourceschange', (ev) => {
    for (const s of ev.removed) releaseHand(s.handedness);
  });
  // controllers and transient pointers (no hand joints): select = hold
  const onSelect = (held) => (ev) => {
    const reader = readers[ev.inputSource.handedness];
    if (reader && !ev.inputSource.hand) reader.selectHeld = held;
  };
  session.addEventListener('selectstart', onSelect(true));
  session.addEventListener('selectend', onSelect(false));
  if (!panel) buildPanel();
  document.body.classList.add('in-xr');
  panelPlaced = false;
  seed.visible = app.placementSource !== 'registration';
  await renderer.xr.setSession(session);
  // A relocalisation moves this page's world under the registration: stop and say so
  // (core/headset/PROTOCOL.md, Safety). So does hiding or blurring the session.
  renderer.xr.getReferenceSpace()?.addEventListener('reset', () => worldLost('reference space reset'));
  session.addEventListener('visibilitychange', () => {
    if (session.visibilityState !== 'visible') worldLost(`session ${session.visibilityState}`);
    else app.worldLost = false;
  });
  applyPlacement();
  updateHud();
}

function onSessionEnd() {
  document.body.classList.remove('in-xr');
  for (const h of ['left', 'right']) releaseHand(h);
  app.session = null;
  panelPlaced = false;
  seed.visible = false;
  dragSphere.visible = false;
  applyPlacement();
  updateHud();
}

function releaseHand(handedness) {
  const hs = handState[handedness];
  if (!hs) return;
  if (hs.lastTracked || hs.lastHold) {
    app.client?.hand(now(), handedness, false, false, vec(readers[handedness].p), null);
  }
  if (hs.capture === 'drag') app.client?.drag(now(), false, dragPose(readers[handedness], hs));
  hs.capture = null;
  hs.lastHold = false;
  hs.lastTracked = false;
  readers[handedness].pinch.reset();
  readers[handedness].selectHeld = false;
}

function buildPanel() {
  panel = new Panel();
  panel.addButton('stop', 'STOP', { x: 0, y: -0.03, w: 0.24, h: 0.09, color: '#d0021b', onPress: sendStop });
  panel.addButton('mode', 'Mode: PUSH/PULL', { x: -0.12, y: -0.115, w: 0.16, h: 0.05, color: '#5a5f66', onPress: toggleMode });
  panel.addButton('register', 'Register', { x: 0.065, y: -0.115, w: 0.1, h: 0.05, color: '#2b6cb0', onPress: startRegistration });
  panel.addButton('accept', 'Accept', { x: 0.17, y: -0.115, w: 0.09, h: 0.05, color: '#2f855a', onPress: acceptRegistration });
  scene.add(panel.group);
  updateHud();
}

const now = () => performance.now() / 1000;

/** The target tool pose: the tool carried by the hand from where it was grabbed. */
function dragPose(reader, hs) {
  const hand = new THREE.Matrix4().compose(reader.p, reader.q, new THREE.Vector3(1, 1, 1));
  if (hs?.handToTool) hand.multiply(hs.handToTool);
  return poseFromMatrix(hand);
}

function toolWorld() {
  app.hologram.root.updateMatrixWorld(true);
  return app.hologram.tcpLink.matrixWorld.clone();
}

function seedPose() {
  seed.updateMatrixWorld(true);
  return poseFromMatrix(seed.matrixWorld);
}

const isController = () => (app.welcome?.role ?? app.role) === 'control';

function onXrFrame(frame) {
  const refSpace = renderer.xr.getReferenceSpace();
  const t = now();
  const viewer = frame.getViewerPose(refSpace);
  if (viewer?.emulatedPosition) worldLost('viewer tracking lost');
  else if (viewer && frame.session.visibilityState === 'visible') app.worldLost = false;
  if (viewer) {
    const vm = new THREE.Matrix4().fromArray(viewer.transform.matrix);
    if (!panelPlaced) {
      panel.placeInFrontOf(vm);
      placeSeedNear(vm);
      panelPlaced = true;
    }
    if (isController() && t - lastHeadSent >= HEAD_PERIOD_S && app.client?.head(t, poseFromTransform(viewer.transform))) {
      lastHeadSent = t;
      app.sent.head++;
    }
  }
  const seen = new Set();
  for (const source of frame.session.inputSources) {
    const h = source.handedness;
    if (!readers[h] || seen.has(h)) continue;
    seen.add(h);
    handFrame(frame, source, refSpace, t);
  }
  for (const h of ['left', 'right']) if (!seen.has(h) && handState[h].lastTracked) releaseHand(h);
  if (meshRequest) {
    const req = meshRequest;
    meshRequest = null;
    const meshes = snapshotMeshes(frame, refSpace);
    driftWatch.uploaded(meshes.map((m) => m.source), t);
    uploadMeshes(meshes).then(req.resolve, req.reject);
  } else if (isController() && !app.uploading && !driftUploading) {
    watchDrift(frame, refSpace, t);
  }
  if (app.mode === 'drag' && app.hologram && !isDragging()) dragSphere.position.copy(app.hologram.tcpWorld());
  dragSphere.visible = app.mode === 'drag' && !!app.hologram;
  if (!app.placement && !app.preview) applyPlacement(); // the hologram follows the seed cube
}

const isDragging = () => handState.left.capture === 'drag' || handState.right.capture === 'drag';

function handFrame(frame, source, refSpace, t) {
  const h = source.handedness;
  const reader = readers[h];
  const hs = handState[h];
  const r = reader.read(frame, source, refSpace);
  const started = r.pinching && !hs.pinching;
  hs.pinching = r.pinching;
  if (!r.pinching) {
    if (hs.capture === 'drag') {
      app.client?.drag(t, false, dragPose(reader, hs));
      app.sent.drag++;
    }
    if (hs.capture === 'seed') {
      if (app.client?.seed(seedPose())) app.sent.seed++;
    }
    hs.capture = null;
  } else if (started) {
    hs.capture = captureFor(r, hs);
  }
  if (hs.capture === 'seed') {
    seed.position.copy(r.p).add(hs.grabOffset);
    const e = new THREE.Euler().setFromQuaternion(r.q, 'YXZ');
    seed.rotation.set(0, e.y + hs.grabYaw, 0);
  } else if (hs.capture === 'drag') {
    dragSphere.position.copy(r.p);
    if (t - hs.lastDrag >= HAND_PERIOD_S) {
      app.client?.drag(t, true, dragPose(reader, hs));
      app.sent.drag++;
      hs.lastDrag = t;
    }
  }
  const hold = r.pinching && hs.capture === null && app.mode === 'push_pull';
  const changed = hold !== hs.lastHold || r.tracked !== hs.lastTracked;
  if (isController() && (changed || t - hs.lastSent >= HAND_PERIOD_S)) {
    if (app.client?.hand(t, h, r.tracked, hold, vec(r.p), r.joints)) {
      app.sent.hand++;
      hs.lastSent = t;
      hs.lastHold = hold;
      hs.lastTracked = r.tracked;
    }
  }
}

function captureFor(r, hs) {
  // a pinch that starts on a button presses it; one on the seed cube or the drag sphere grabs it
  let button = panel?.buttonAt(r.p) ?? null;
  if (!button && r.ray) button = panel?.buttonOnRay(r.ray) ?? null;
  if (button) {
    panel.press(button);
    return 'button';
  }
  if (seed.visible && r.p.distanceTo(seed.getWorldPosition(new THREE.Vector3())) < 0.1) {
    return grabSeed(r, hs);
  }
  if (dragSphere.visible && app.hologram && r.p.distanceTo(dragSphere.position) < 0.07) {
    const hand = new THREE.Matrix4().compose(r.p, r.q, new THREE.Vector3(1, 1, 1));
    hs.handToTool = hand.invert().multiply(toolWorld());
    hs.lastDrag = -1;
    return 'drag';
  }
  return null;
}

function grabSeed(r, hs) {
  hs.grabOffset = seed.position.clone().sub(r.p);
  const e = new THREE.Euler().setFromQuaternion(r.q, 'YXZ');
  hs.grabYaw = seed.rotation.y - e.y;
  return 'seed';
}

function placeSeedNear(viewerMatrix) {
  const eye = new THREE.Vector3().setFromMatrixPosition(viewerMatrix);
  const fwd = new THREE.Vector3(0, 0, -1).transformDirection(viewerMatrix);
  fwd.y = 0;
  if (fwd.lengthSq() < 1e-6) fwd.set(0, 0, -1);
  fwd.normalize();
  if (!seed.userData.placed) {
    seed.position.copy(eye).addScaledVector(fwd, 0.9);
    seed.position.y = Math.max(0.06, eye.y - 0.9);
    seed.rotation.set(0, Math.atan2(-fwd.x, -fwd.z), 0); // its front faces the operator
    seed.userData.placed = true;
  }
}

// ---------------------------------------------------------------------------------------------
// Commands
/** Tracking of the headset's world was lost (`why`): stop, then world_reset, once per loss. */
function worldLost(why) {
  if (app.worldLost) return;
  app.worldLost = true;
  sendStop();
  app.client?.worldReset();
  app.lastError = `world reset: ${why}`;
  updateHud();
}

function sendStop() {
  app.client?.stop();
  for (const h of ['left', 'right']) {
    if (handState[h].capture === 'drag') app.client?.drag(now(), false, dragPose(readers[h], handState[h]));
    handState[h].capture = 'button'; // the pinch that pressed Stop never becomes a hold
  }
}

function setMode(mode) {
  app.mode = mode;
  app.modeSetAt = now();
  app.client?.mode(mode);
  updateHud();
}

function toggleMode() { setMode(app.mode === 'drag' ? 'push_pull' : 'drag'); }

function acceptRegistration() {
  if (app.registration?.status === 'done') app.client?.acceptRegistration();
}

/** Register: sends the seed, uploads the detected meshes, ends the upload, asks to register. */
function startRegistration() {
  if (!app.session || app.uploading) return;
  app.uploading = 'collecting the spatial mesh…';
  updateHud();
  new Promise((resolve, reject) => { meshRequest = { resolve, reject }; })
    .then(() => {
      app.uploading = null;
      if (seed.userData.placed && app.client?.seed(seedPose())) app.sent.seed++;
      app.client?.register();
      app.registration = { status: 'running', progress: 0 };
      updateHud();
    })
    .catch((e) => {
      app.uploading = null;
      app.lastError = e.message;
      updateHud();
    });
}

/**
 * While a registration is accepted: every DRIFT_PERIOD_S the detected meshes that changed since
 * their last upload go up again, marked as a drift check (PROTOCOL.md, Drift checks).
 */
function watchDrift(frame, refSpace, t) {
  const changed = driftWatch.due(t, app.registration?.status === 'accepted', frame.detectedMeshes ?? []);
  if (changed.length === 0) return;
  driftWatch.uploaded(changed, t);
  driftUploading = true;
  uploadMeshes(snapshotMeshes(frame, refSpace, changed), 'drift')
    .then(() => { app.sent.drift++; })
    .catch((e) => { app.lastError = `drift check: ${e.message}`; updateHud(); })
    .finally(() => { driftUploading = false; });
}

/**
 * The detected meshes (or, without them, the detected planes) as world-frame triangles, each with
 * its id and `source` (the XRMesh or XRPlane). `only`: these meshes, not every detected one.
 */
function snapshotMeshes(frame, refSpace, only = null) {
  const out = [];
  const push = (source, space, vertices, indices) => {
    const pose = frame.getPose(space, refSpace);
    if (!pose || !vertices || !indices || indices.length < 3) return;
    const m = new THREE.Matrix4().fromArray(pose.transform.matrix);
    const world = new Float32Array(vertices.length);
    const v = new THREE.Vector3();
    for (let i = 0; i < vertices.length; i += 3) {
      v.set(vertices[i], vertices[i + 1], vertices[i + 2]).applyMatrix4(m);
      world[i] = v.x; world[i + 1] = v.y; world[i + 2] = v.z;
    }
    out.push({ id: meshIds.of(source), source, vertices: world, indices: Uint32Array.from(indices) });
  };
  for (const mesh of only ?? frame.detectedMeshes ?? []) push(mesh, mesh.meshSpace, mesh.vertices, mesh.indices);
  if (out.length === 0 && !only) {
    for (const plane of frame.detectedPlanes ?? []) {
      const poly = plane.polygon;
      if (!poly || poly.length < 3) continue;
      const vertices = new Float32Array(poly.length * 3);
      poly.forEach((p, i) => { vertices[3 * i] = p.x; vertices[3 * i + 1] = p.y; vertices[3 * i + 2] = p.z; });
      const indices = [];
      for (let i = 1; i + 1 < poly.length; ++i) indices.push(0, i, i + 1);
      push(plane, plane.planeSpace, vertices, indices);
    }
  }
  return out;
}

/**
 * Uploads meshes in chunks of at most MESH_CHUNK_TRIANGLES triangles (binary HGM1), each chunk
 * under its mesh's id. `purpose` 'drift': a drift check's re-upload, without progress on the HUD.
 */
async function uploadMeshes(meshes, purpose = null) {
  if (meshes.length === 0) throw new Error('the headset reports no spatial mesh or planes to register against');
  const chunks = [];
  for (const mesh of meshes) {
    for (let first = 0; first < mesh.indices.length; first += 3 * MESH_CHUNK_TRIANGLES) {
      chunks.push({ id: mesh.id, ...rebase(mesh, first, Math.min(mesh.indices.length, first + 3 * MESH_CHUNK_TRIANGLES)) });
    }
  }
  let n = 1;
  for (const c of chunks) {
    if (!purpose) {
      app.uploading = `uploading mesh ${n}/${chunks.length}`;
      updateHudThrottled();
    }
    if (!app.client?.sendBinary(encodeMeshBinary(c.id, c.vertices, c.indices))) {
      throw new Error('the connection closed during the mesh upload');
    }
    app.sent.mesh++;
    n++;
    await app.client.drained();
  }
  app.client.meshDone(purpose);
}

function rebase(mesh, begin, end) {
  const map = new Map();
  const vertices = [];
  const indices = new Uint32Array(end - begin);
  for (let i = begin; i < end; ++i) {
    const old = mesh.indices[i];
    let n = map.get(old);
    if (n === undefined) {
      n = map.size;
      map.set(old, n);
      vertices.push(mesh.vertices[3 * old], mesh.vertices[3 * old + 1], mesh.vertices[3 * old + 2]);
    }
    indices[i - begin] = n;
  }
  return { vertices: Float32Array.from(vertices), indices };
}

// ---------------------------------------------------------------------------------------------
// Wiring
ui.enterXr.addEventListener('click', () => {
  enterXr().catch((e) => {
    app.lastError = `could not start the immersive session: ${e.message}`;
    updateHud();
  });
});
ui.stop.addEventListener('click', sendStop);
ui.modePush.addEventListener('click', () => setMode('push_pull'));
ui.modeDrag.addEventListener('click', () => setMode('drag'));
ui.register.addEventListener('click', startRegistration);
ui.accept.addEventListener('click', acceptRegistration);
ui.pair.addEventListener('submit', (ev) => {
  ev.preventDefault();
  const token = ui.token.value.trim();
  if (!token) return;
  app.role = ui.observe.checked ? 'observe' : 'control';
  app.client?.close();
  connect(token);
});
window.addEventListener('pagehide', () => {
  // stop first, then close: the workstation stops on either
  app.client?.stop();
  app.client?.close();
});

const frameStats = { frames: 0, busyMs: 0 };
renderer.setAnimationLoop((time, frame) => {
  const start = performance.now();
  if (frame) onXrFrame(frame);
  renderer.render(scene, camera);
  frameStats.frames++;
  frameStats.busyMs += performance.now() - start;
});

detectXr();
const token = tokenFromFragment() ?? localStorage.getItem(TOKEN_KEY);
if (token) connect(token);
else {
  ui.pair.hidden = false;
  setStatus('Not paired: type the token shown at the workstation, or scan its QR code.', 'unpaired');
}
