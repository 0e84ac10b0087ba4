// Small rigid-transform helpers for the tests (4×4 row-major arrays), the z-up ↔ y-up frame
// change of DESIGN.md, and a synthetic environment: the KR 5 arc's visual meshes posed by its
// URDF at joints q, placed in the headset world, on a floor, as an @iwer/sem scene.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { robotDir, urdfPath } from './paths.mjs';

export const identity = () => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

export function mul(a, b) {
  const r = new Array(16).fill(0);
  for (let i = 0; i < 4; ++i) for (let j = 0; j < 4; ++j) for (let k = 0; k < 4; ++k) r[4 * i + j] += a[4 * i + k] * b[4 * k + j];
  return r;
}

export function apply(m, p) {
  return [0, 1, 2].map((i) => m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3]);
}

export function invert(m) {
  // rigid: [R t]^-1 = [R^T, -R^T t]
  const r = identity();
  for (let i = 0; i < 3; ++i) for (let j = 0; j < 3; ++j) r[4 * i + j] = m[4 * j + i];
  for (let i = 0; i < 3; ++i) r[4 * i + 3] = -(r[4 * i] * m[3] + r[4 * i + 1] * m[7] + r[4 * i + 2] * m[11]);
  return r;
}

export function fromPose({ p, q }) {
  const [x, y, z, w] = q;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), p[0],
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), p[1],
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), p[2],
    0, 0, 0, 1,
  ];
}

export function toPose(m) {
  const t = m[0] + m[5] + m[10];
  let x, y, z, w;
  if (t > 0) {
    const s = Math.sqrt(t + 1) * 2;
    w = s / 4; x = (m[9] - m[6]) / s; y = (m[2] - m[8]) / s; z = (m[4] - m[1]) / s;
  } else if (m[0] > m[5] && m[0] > m[10]) {
    const s = Math.sqrt(1 + m[0] - m[5] - m[10]) * 2;
    w = (m[9] - m[6]) / s; x = s / 4; y = (m[1] + m[4]) / s; z = (m[2] + m[8]) / s;
  } else if (m[5] > m[10]) {
    const s = Math.sqrt(1 + m[5] - m[0] - m[10]) * 2;
    w = (m[2] - m[8]) / s; x = (m[1] + m[4]) / s; y = s / 4; z = (m[6] + m[9]) / s;
  } else {
    const s = Math.sqrt(1 + m[10] - m[0] - m[5]) * 2;
    w = (m[4] - m[1]) / s; x = (m[2] + m[8]) / s; y = (m[6] + m[9]) / s; z = s / 4;
  }
  return { p: [m[3], m[7], m[11]], q: [x, y, z, w] };
}

/** z-up world → y-up headset world: (x, y, z) ↦ (x, z, −y) (DESIGN.md: x = x_h, y = −z_h, z = y_h). */
export const T_headset_world = [1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1];

/** `--world-base x,y,z,yaw_deg` as T_world_base (z-up). */
export function worldBase(x, y, z, yawDeg) {
  const c = Math.cos((yawDeg * Math.PI) / 180);
  const s = Math.sin((yawDeg * Math.PI) / 180);
  return [c, -s, 0, x, s, c, 0, y, 0, 0, 1, z, 0, 0, 0, 1];
}

function rpy(r, p, y) {
  const cr = Math.cos(r), sr = Math.sin(r), cp = Math.cos(p), sp = Math.sin(p), cy = Math.cos(y), sy = Math.sin(y);
  return [
    cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, 0,
    sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr, 0,
    -sp, cp * sr, cp * cr, 0, 0, 0, 0, 1,
  ];
}

function axisAngle([x, y, z], a) {
  const c = Math.cos(a), s = Math.sin(a), t = 1 - c;
  return [
    t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0,
    t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0,
    t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0, 0, 0, 0, 1,
  ];
}

const nums = (s, d) => (s ? s.trim().split(/\s+/).map(Number) : d);

/** Each link's T_base_link at joints q (movable joints in file order, base → tip). */
export function linkTransforms(q) {
  const urdf = readFileSync(urdfPath, 'utf8');
  const joints = [];
  for (const m of urdf.matchAll(/<joint\s+name="([^"]+)"\s+type="([^"]+)"[^>]*>([\s\S]*?)<\/joint>/g)) {
    const body = m[3];
    const origin = /<origin([^>]*)\/>/.exec(body)?.[1] ?? '';
    joints.push({
      name: m[1], type: m[2],
      parent: /<parent\s+link="([^"]+)"/.exec(body)[1],
      child: /<child\s+link="([^"]+)"/.exec(body)[1],
      xyz: nums(/xyz="([^"]+)"/.exec(origin)?.[1], [0, 0, 0]),
      rpy: nums(/rpy="([^"]+)"/.exec(origin)?.[1], [0, 0, 0]),
      axis: nums(/<axis\s+xyz="([^"]+)"/.exec(body)?.[1], [1, 0, 0]),
    });
  }
  const T = { base_link: identity() };
  let i = 0;
  const movable = new Map(joints.filter((j) => j.type !== 'fixed').map((j) => [j.name, i++]));
  let changed = true;
  while (changed) {
    changed = false;
    for (const j of joints) {
      if (T[j.child] || !T[j.parent]) continue;
      let m = mul(T[j.parent], mul([1, 0, 0, j.xyz[0], 0, 1, 0, j.xyz[1], 0, 0, 1, j.xyz[2], 0, 0, 0, 1], rpy(...j.rpy)));
      if (movable.has(j.name)) m = mul(m, axisAngle(j.axis, q[movable.get(j.name)]));
      T[j.child] = m;
      changed = true;
    }
  }
  return T;
}

function readStl(path) {
  const b = readFileSync(path);
  const n = b.readUInt32LE(80);
  if (84 + n * 50 !== b.length) throw new Error(`${path}: not a binary STL`);
  const tris = [];
  for (let i = 0; i < n; ++i) {
    const o = 84 + i * 50 + 12;
    tris.push([0, 1, 2].map((k) => [0, 1, 2].map((c) => b.readFloatLE(o + 12 * k + 4 * c))));
  }
  return tris;
}

/** An @iwer/sem scene: the robot at q, its base at T_headset_base, a 4 m × 4 m floor at y = floorY. */
export function robotCellScene(q, T_headset_base, floorY = 0) {
  const T = linkTransforms(q);
  const vertices = [];
  const indices = [];
  const urdf = readFileSync(urdfPath, 'utf8');
  for (const m of urdf.matchAll(/<link\s+name="([^"]+)">([\s\S]*?)<\/link>/g)) {
    const visual = /<visual>[\s\S]*?<mesh\s+filename="package:\/\/[^/]+\/([^"]+)"/.exec(m[2]);
    if (!visual) continue;
    const M = mul(T_headset_base, T[m[1]]);
    for (const tri of readStl(join(robotDir, visual[1]))) {
      for (const v of tri) { indices.push(vertices.length / 3); vertices.push(...apply(M, v)); }
    }
  }
  const c = apply(T_headset_base, [0, 0, 0]);
  const f = [[-2, -2], [2, -2], [2, 2], [-2, 2]].map(([dx, dz]) => [c[0] + dx, floorY, c[2] + dz]);
  const first = vertices.length / 3;
  for (const v of f) vertices.push(...v);
  indices.push(first, first + 2, first + 1, first, first + 3, first + 2);
  const b64 = (typed) => Buffer.from(typed.buffer).toString('base64');
  return {
    type: 'scene', version: 1,
    spatialEntities: [{
      uuid: 'b7c1a0de-0000-4000-8000-00000000c311',
      semanticLabel_META: 'GLOBAL_MESH',
      locatable_META: { position: { x: 0, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
      triangleMesh_META: { vertices: b64(Float32Array.from(vertices)), indices: b64(Uint32Array.from(indices)) },
    }],
    triangleCount: indices.length / 3,
  };
}
