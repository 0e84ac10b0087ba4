// The hologram: the robot built from the URDF in `welcome` (its mesh URIs already rewritten by
// the workstation to URLs on itself), posed from `state`. The held link turns yellow; a ghost
// shows the commanded joints when the robot lags behind them.
import * as THREE from 'three';
import URDFLoader from 'urdf-loader';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';

const HELD_COLOR = new THREE.Color(1.0, 0.85, 0.0); // the paper's yellow
const LAG_RAD = 0.02; // a ghost appears when a commanded joint leads the measured one by more

// The workstation rewrites the URDF's mesh URIs to URLs on itself. A relative URL, or a
// package:// URI left as it was, resolves against `mesh_base_url`.
function resolveMeshUrl(path, meshBaseUrl) {
  const rel = path.replace(/^package:\/\/[^/]+\//, '');
  return new URL(rel, meshBaseUrl).href;
}

/** Loads the robot of a `welcome`; resolves with a Hologram once every mesh has arrived. */
export async function loadHologram(welcome) {
  const robotInfo = welcome.robot;
  const loader = new URDFLoader();
  const stl = new STLLoader();
  const pending = [];
  let base = new URL(robotInfo.mesh_base_url || '.', window.location.href).href;
  if (!base.endsWith('/')) base += '/';
  loader.packages = (pkg) => `package://${pkg}`; // kept as they are; resolved below
  loader.loadMeshCb = (path, manager, material, done) => {
    const url = resolveMeshUrl(path, base);
    pending.push(new Promise((resolve, reject) => {
      if (!/\.stl$/i.test(url)) {
        reject(new Error(`mesh format not supported by the web client: ${url}`));
        return;
      }
      stl.load(url, (geometry) => {
        geometry.computeVertexNormals();
        const mesh = new THREE.Mesh(geometry, material); // the URDF's <material> colour
        done(mesh);
        resolve();
      }, undefined, () => reject(new Error(`could not load the robot mesh ${url}`)));
    }));
  };
  const robot = loader.parse(robotInfo.urdf);
  await Promise.all(pending);
  return new Hologram(robot, robotInfo);
}

export class Hologram {
  constructor(robot, robotInfo) {
    this.robot = robot;
    this.jointNames = robotInfo.joints.map((j) => j.name);
    this.root = new THREE.Group();
    this.root.name = 'hologram';
    this.root.matrixAutoUpdate = false;
    this.root.add(robot);
    this.links = new Map();
    this.baseColors = new Map();
    robot.traverse((o) => {
      if (o.isURDFLink) this.links.set(o.name, o);
      if (o.isMesh) {
        // urdf-loader gives each visual the URDF's colour; keep it to restore after a hold
        o.material = o.material.clone();
        o.material.color.convertSRGBToLinear(); // URDF colours are sRGB; three.js works linear
        o.material.transparent = true;
        o.material.opacity = 0.85;
        this.baseColors.set(o, o.material.color.clone());
      }
    });
    this.ghost = robot.clone(true);
    this.ghost.traverse((o) => {
      if (o.isMesh) {
        o.material = new THREE.MeshBasicMaterial({
          color: 0x66ccff, transparent: true, opacity: 0.25, depthWrite: false,
        });
      }
    });
    this.ghost.visible = false;
    this.root.add(this.ghost);
    this.heldLink = null;
    this.tcpLink = this.links.get('tool0') ?? this.links.get('flange') ?? [...this.links.values()].pop();
  }

  /** Places the robot base in the WebXR world (T_world_base as a three.js matrix). */
  place(matrix) {
    this.root.matrix.copy(matrix);
    this.root.matrixWorldNeedsUpdate = true;
  }

  /** Poses the robot from a `state` message. */
  applyState(state) {
    if (!Array.isArray(state.q)) return;
    this.jointNames.forEach((name, i) => {
      if (Number.isFinite(state.q[i])) this.robot.setJointValue(name, state.q[i]);
    });
    let lag = false;
    if (Array.isArray(state.q_cmd) && state.q_cmd.length === state.q.length) {
      this.jointNames.forEach((name, i) => {
        if (Number.isFinite(state.q_cmd[i])) this.ghost.setJointValue(name, state.q_cmd[i]);
        if (Math.abs(state.q_cmd[i] - state.q[i]) > LAG_RAD) lag = true;
      });
    }
    this.ghost.visible = lag;
    this.setHeld(state.held_link ?? null);
  }

  setHeld(linkName) {
    if (linkName === this.heldLink) return;
    this.heldLink = linkName;
    for (const [mesh, color] of this.baseColors) mesh.material.color.copy(color);
    const link = linkName ? this.links.get(linkName) : null;
    if (!link) return;
    link.traverse((o) => {
      // only this link's own visuals, not the links below it in the chain
      if (o.isMesh && nearestLink(o) === link) o.material.color.copy(HELD_COLOR);
    });
  }

  /** The TCP position in the WebXR world. */
  tcpWorld(out = new THREE.Vector3()) {
    this.root.updateMatrixWorld(true);
    return this.tcpLink.getWorldPosition(out);
  }
}

function nearestLink(o) {
  let p = o.parent;
  while (p && !p.isURDFLink) p = p.parent;
  return p;
}
