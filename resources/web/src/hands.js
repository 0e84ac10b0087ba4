// Hand input: the pinch point, a pinch with hysteresis on the thumb-index distance, and the
// 25 WebXR hand joints. Controllers stand in where a device has no hands: select = hold.
import * as THREE from 'three';

/** The 25 joints of the WebXR Hand Input spec, in its order. */
export const HAND_JOINTS = [
  'wrist',
  'thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip',
  'index-finger-metacarpal', 'index-finger-phalanx-proximal', 'index-finger-phalanx-intermediate',
  'index-finger-phalanx-distal', 'index-finger-tip',
  'middle-finger-metacarpal', 'middle-finger-phalanx-proximal', 'middle-finger-phalanx-intermediate',
  'middle-finger-phalanx-distal', 'middle-finger-tip',
  'ring-finger-metacarpal', 'ring-finger-phalanx-proximal', 'ring-finger-phalanx-intermediate',
  'ring-finger-phalanx-distal', 'ring-finger-tip',
  'pinky-finger-metacarpal', 'pinky-finger-phalanx-proximal', 'pinky-finger-phalanx-intermediate',
  'pinky-finger-phalanx-distal', 'pinky-finger-tip',
];

/** Pinch hysteresis: closes below `close` metres thumb-index distance, opens above `open`. */
export const PINCH_CLOSE_M = 0.02;
export const PINCH_OPEN_M = 0.04;

export class PinchHysteresis {
  constructor(close = PINCH_CLOSE_M, open = PINCH_OPEN_M) {
    this.close = close;
    this.open = open;
    this.pinching = false;
  }

  /** Feeds one distance (metres); returns whether the hand is pinching. */
  update(distance) {
    if (this.pinching && distance > this.open) this.pinching = false;
    else if (!this.pinching && distance < this.close) this.pinching = true;
    return this.pinching;
  }

  reset() { this.pinching = false; }
}

/**
 * Reads one input source in one frame. Returns {tracked, pinching, p (Vector3), q (Quaternion),
 * joints ([[x,y,z]×25] or null), ray (Matrix4 or null)}.
 */
export class HandReader {
  constructor(handedness) {
    this.handedness = handedness;
    this.pinch = new PinchHysteresis();
    this.selectHeld = false; // controllers: select = hold
    this.p = new THREE.Vector3();
    this.q = new THREE.Quaternion();
    this.lastTracked = false;
  }

  read(frame, source, refSpace) {
    const out = { tracked: false, pinching: false, p: this.p, q: this.q, joints: null, ray: null };
    if (source && source.targetRaySpace) {
      const ray = frame.getPose(source.targetRaySpace, refSpace);
      if (ray) out.ray = new THREE.Matrix4().fromArray(ray.transform.matrix);
    }
    if (source && source.hand) {
      const poses = [];
      for (const name of HAND_JOINTS) {
        const space = source.hand.get(name);
        const pose = space ? frame.getJointPose(space, refSpace) : null;
        if (!pose) { poses.length = 0; break; }
        poses.push(pose);
      }
      if (poses.length === HAND_JOINTS.length) {
        const thumb = poses[4].transform.position;
        const index = poses[9].transform.position;
        const d = Math.hypot(thumb.x - index.x, thumb.y - index.y, thumb.z - index.z);
        out.tracked = true;
        out.pinching = this.pinch.update(d);
        this.p.set((thumb.x + index.x) / 2, (thumb.y + index.y) / 2, (thumb.z + index.z) / 2);
        const w = poses[0].transform.orientation;
        this.q.set(w.x, w.y, w.z, w.w);
        out.joints = poses.map((jp) => {
          const v = jp.transform.position;
          return [round(v.x), round(v.y), round(v.z)];
        });
      } else {
        this.pinch.reset();
      }
    } else if (source && (source.gripSpace || source.targetRaySpace)) {
      const pose = frame.getPose(source.gripSpace ?? source.targetRaySpace, refSpace);
      if (pose) {
        const { position: v, orientation: o } = pose.transform;
        out.tracked = true;
        out.pinching = this.selectHeld;
        this.p.set(v.x, v.y, v.z);
        this.q.set(o.x, o.y, o.z, o.w);
      }
    }
    if (!out.tracked) this.pinch.reset();
    this.lastTracked = out.tracked;
    return out;
  }
}

const round = (v) => Math.round(v * 1e5) / 1e5;
