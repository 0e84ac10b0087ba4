// The drift watch (core/headset/PROTOCOL.md, "Drift checks"): while a registration is accepted
// the headset refines its spatial map, and the room may shift under the hologram. Every
// DRIFT_PERIOD_S the page re-uploads the meshes whose lastChangedTime changed since it last
// uploaded them, each under the id it had before, so the workstation replaces just those.

/** Seconds between two looks at the detected meshes. */
export const DRIFT_PERIOD_S = 5;

/** One id per detected mesh (XRMesh, XRPlane), kept for its lifetime: all its chunks carry it. */
export class MeshIds {
  constructor() {
    this.ids = new WeakMap();
    this.next = 1;
  }

  of(mesh) {
    let id = this.ids.get(mesh);
    if (id === undefined) {
      id = this.next++;
      this.ids.set(mesh, id);
    }
    return id;
  }
}

/** Which meshes to re-upload, and when. */
export class DriftWatch {
  constructor(periodS = DRIFT_PERIOD_S) {
    this.periodS = periodS;
    this.sent = new WeakMap(); // mesh → its lastChangedTime when it was last uploaded
    this.lastLook = -Infinity;
  }

  /** A registration was accepted at `t` (s): the first look is a period later. */
  accepted(t) { this.lastLook = t; }

  /** `meshes` were uploaded at `t` (s) as they are now. */
  uploaded(meshes, t) {
    for (const m of meshes) this.sent.set(m, m.lastChangedTime);
    this.lastLook = t;
  }

  /**
   * The meshes to re-upload at `t`: none unless a registration is `accepted` and a period has
   * passed since the last look; then those new or changed since their last upload.
   */
  due(t, accepted, meshes) {
    if (!accepted || t - this.lastLook < this.periodS) return [];
    this.lastLook = t;
    return [...meshes].filter((m) => !this.sent.has(m) || this.sent.get(m) !== m.lastChangedTime);
  }
}
