// Poses on the wire and three.js matrices. The page stays in the WebXR world frame (y up):
// the workstation converts to its z-up world at its boundary, nowhere here.
import * as THREE from 'three';

const round = (v) => Math.round(v * 1e6) / 1e6; // micrometres: enough, and short messages

/** A protocol pose {p:[x,y,z], q:[x,y,z,w]} from a three.js matrix. */
export function poseFromMatrix(m) {
  const p = new THREE.Vector3();
  const q = new THREE.Quaternion();
  const s = new THREE.Vector3();
  m.decompose(p, q, s);
  return { p: [round(p.x), round(p.y), round(p.z)], q: [round(q.x), round(q.y), round(q.z), round(q.w)] };
}

/** A protocol pose from a WebXR XRRigidTransform. */
export function poseFromTransform(t) {
  const { position: p, orientation: q } = t;
  return { p: [round(p.x), round(p.y), round(p.z)], q: [round(q.x), round(q.y), round(q.z), round(q.w)] };
}

/** A three.js matrix from a protocol pose; null when the pose is missing or malformed. */
export function matrixFromPose(pose) {
  if (!pose || !Array.isArray(pose.p) || !Array.isArray(pose.q) || pose.p.length !== 3 || pose.q.length !== 4) {
    return null;
  }
  const q = new THREE.Quaternion(pose.q[0], pose.q[1], pose.q[2], pose.q[3]).normalize();
  return new THREE.Matrix4().compose(new THREE.Vector3(...pose.p), q, new THREE.Vector3(1, 1, 1));
}

export const vec = (v) => [round(v.x), round(v.y), round(v.z)];
