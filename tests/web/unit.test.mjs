// The web client's pure parts, without a browser: the pinch hysteresis, the HGM1 encoding, the
// token fragment, and the pose ↔ matrix round trip against the tests' own geometry helpers.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { PinchHysteresis, PINCH_CLOSE_M, PINCH_OPEN_M, HAND_JOINTS } from '../../resources/web/src/hands.js';
import { encodeMeshBinary, tokenFromFragment, serverUrl, REFUSALS } from '../../resources/web/src/protocol.js';
import { matrixFromPose, poseFromMatrix } from '../../resources/web/src/frames.js';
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
