// The web client's pure parts, without a browser: the pinch hysteresis, the HGM1 encoding, the
// token fragment, the pose ↔ matrix round trip against the tests' own geometry helpers, the
// drift watch's re-uploads and the registration line's wording.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PinchHysteresis, PINCH_CLOSE_M, PINCH_OPEN_M, HAND_JOINTS } from '../../resources/web/src/hands.js';
import { encodeMeshBinary, tokenFromFragment, serverUrl, REFUSALS } from '../../resources/web/src/protocol.js';
import { matrixFromPose, poseFromMatrix } from '../../resources/web/src/frames.js';
import { DriftWatch, DRIFT_PERIOD_S, MeshIds } from '../../resources/web/src/drift.js';
import { registrationSummary } from '../../resources/web/src/summary.js';
import { fromPose, toPose, mul, worldBase, T_headset_world } from './geometry.mjs';

test('the pinch closes below 2 cm, opens above 4 cm and does not flicker between', () => {
  const h = new PinchHysteresis();
  assert.equal(PINCH_CLOSE_M < PINCH_OPEN_M, true);
  const seq = [0.08, 0.05, 0.021, 0.019, 0.03, 0.039, 0.025, 0.041, 0.03, 0.019];
  assert.deepEqual(seq.map((d) => h.update(d)), [false, false, false, true, true, true, true, false, false, true]);
  h.reset();
  assert.equal(h.update(0.03), false, 'after a reset the pinch starts open');
});

test('the hand joints are the 25 of the WebXR Hand Input spec, wrist first', () => {
  assert.equal(HAND_JOINTS.length, 25);
  assert.equal(new Set(HAND_JOINTS).size, 25);
  assert.equal(HAND_JOINTS[0], 'wrist');
  assert.equal(HAND_JOINTS[4], 'thumb-tip');
  assert.equal(HAND_JOINTS[9], 'index-finger-tip');
  assert.equal(HAND_JOINTS[24], 'pinky-finger-tip');
});

test('a mesh chunk encodes as HGM1, little-endian, byte count exact', () => {
  const v = Float32Array.from([0, 1, 2, 3.5, -4, 5e-3, 6, 7, 8]);
  const i = Uint32Array.from([0, 1, 2]);
  const buf = Buffer.from(encodeMeshBinary(7, v, i));
  assert.equal(buf.toString('latin1', 0, 4), 'HGM1');
  assert.equal(buf.readUInt32LE(4), 7);
  assert.equal(buf.readUInt32LE(8), 3);
  assert.equal(buf.readUInt32LE(12), 3);
  assert.equal(buf.length, 16 + 9 * 4 + 3 * 4);
  assert.deepEqual([...Array(9).keys()].map((k) => buf.readFloatLE(16 + 4 * k)), [...v]);
  assert.deepEqual([0, 1, 2].map((k) => buf.readUInt32LE(52 + 4 * k)), [0, 1, 2]);
});

test('the token comes from the #token= fragment; the socket from the page origin', () => {
  assert.equal(tokenFromFragment('#token=abc123'), 'abc123');
  assert.equal(tokenFromFragment('#x=1&token=a%2Bb'), 'a+b');
  assert.equal(tokenFromFragment('#token='), null);
  assert.equal(tokenFromFragment(''), null);
  assert.equal(serverUrl({ protocol: 'https:', host: '10.0.0.5:8765' }), 'wss://10.0.0.5:8765/');
  assert.equal(serverUrl({ protocol: 'http:', host: '127.0.0.1:8765' }), 'ws://127.0.0.1:8765/');
  for (const code of [4001, 4002, 4003, 1009]) assert.match(REFUSALS[code], /^Refused: /);
});

test('poses round-trip through three.js matrices as the protocol orders them (q = x, y, z, w)', () => {
  const T = mul(T_headset_world, worldBase(0.4, 1.2, 0.1, 72));
  const pose = toPose(T);
  const m = matrixFromPose(pose);
  const back = poseFromMatrix(m);
  const M = fromPose(back);
  for (let k = 0; k < 16; ++k) assert.ok(Math.abs(M[k] - T[k]) < 1e-5, `element ${k}: ${M[k]} vs ${T[k]}`);
  assert.equal(matrixFromPose({ p: [0, 0], q: [0, 0, 0, 1] }), null);
  assert.equal(matrixFromPose(null), null);
});

test('the drift watch re-uploads only after an accept, only changed meshes, every 5 s', () => {
  assert.equal(DRIFT_PERIOD_S, 5);
  const a = { lastChangedTime: 100 };
  const b = { lastChangedTime: 100 };
  const watch = new DriftWatch();
  watch.uploaded([a, b], 10); // Register's upload
  a.lastChangedTime = 200;
  assert.deepEqual(watch.due(30, false, [a, b]), [], 'nothing before a registration is accepted');
  watch.accepted(31);
  assert.deepEqual(watch.due(35, true, [a, b]), [], 'nothing within 5 s of the accept');
  assert.deepEqual(watch.due(36, true, [a, b]), [a], 'the changed mesh only');
  watch.uploaded([a], 36);
  assert.deepEqual(watch.due(38, true, [a, b]), [], 'the next look waits 5 s');
  assert.deepEqual(watch.due(41, true, [a, b]), [], 'nothing changed since');
  const c = { lastChangedTime: 400 };
  b.lastChangedTime = 300;
  assert.deepEqual(watch.due(46, true, [a, b, c]), [b, c], 'a changed and a new mesh');
  const ids = new MeshIds();
  assert.deepEqual([ids.of(a), ids.of(b), ids.of(a), ids.of(c)], [1, 2, 1, 3], 'a mesh keeps its id');
});

test('the registration line names how the robot was placed', () => {
  const state = (placement, extra = {}) => ({ placement, ...extra });
  assert.equal(registrationSummary({ state: state('none') }), 'none yet');
  assert.equal(registrationSummary({ state: state('accepted') }), 'registered at the workstation');
  assert.equal(registrationSummary({ state: state('accepted'), registration: { status: 'accepted', rms_mm: 7.94 } }),
    'accepted, RMS 7.9 mm');
  assert.equal(registrationSummary({ state: state('accepted', { drift_mm: 2.2, drift_deg: 0.08 }), registration: { status: 'accepted', rms_mm: 7.94 } }),
    'accepted, RMS 7.9 mm, map drift 2 mm / 0.1°');
  assert.equal(registrationSummary({ state: state('manual'), placedByWelcome: true }), 'placed by hand at the workstation');
  assert.equal(registrationSummary({ state: state('unverified') }), 'restored from a cell file, not verified: register again');
  assert.equal(registrationSummary({ state: state('stale'), registration: { status: 'stale', message: 'the headset Quest 3 reported a reset of its world frame: the registration is stale; register and accept again' } }),
    'stale: the headset relocalised; register again');
  assert.equal(registrationSummary({
    state: state('stale'),
    registration: { status: 'stale', drift_mm: 31, drift_deg: 0.4, message: 'the spatial map moved 31 mm / 0.4° under the robot: register again' },
  }), 'stale: the spatial map moved 31 mm / 0.4° under the robot: register again');
  // a run of this headset's, and the upload before it, say where it is
  assert.equal(registrationSummary({ state: state('accepted'), registration: { status: 'running', progress: 0.62 } }), 'running 62 %');
  assert.equal(registrationSummary({ state: state('manual'), registration: { status: 'done', rms_mm: 8, gate: 'accepted' } }),
    'done, RMS 8.0 mm, gate accepted (not accepted yet)');
  assert.equal(registrationSummary({ state: state('manual'), uploading: 'uploading mesh 2/9' }), 'uploading mesh 2/9');
  // a rejection on a one-sided scan says where to scan from as well
  assert.equal(registrationSummary({
    state: state('none'),
    registration: { status: 'rejected', gate: 'only 83% of the scan near the robot lies on it (need 88%): misaligned', advice: "the scan shows the robot's left side only: scan it from its right" },
  }), "rejected: only 83% of the scan near the robot lies on it (need 88%): misaligned; the scan shows the robot's left side only: scan it from its right");
  assert.equal(registrationSummary({ state: state('none'), registration: { status: 'rejected', gate: 'fitness 0.21 is below 0.30: the model does not match the scan' } }),
    'rejected: fitness 0.21 is below 0.30: the model does not match the scan');
  // before the first state: the welcome's placement
  assert.equal(registrationSummary({ placedByWelcome: true }), 'placed by the workstation');
  assert.equal(registrationSummary({}), 'none yet');
});
