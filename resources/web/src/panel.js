// The in-headset panel: the big Stop button, mode, Register/Accept, and the HUD text.
// Buttons are pressed by pinching on them (near) or by a pinch/select along the hand's ray (far).
import * as THREE from 'three';

function labelTexture(text, width, height, background, color = '#ffffff', px = 64) {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const texture = new THREE.CanvasTexture(canvas);
  const draw = (t, bg = background) => {
    const g = canvas.getContext('2d');
    g.fillStyle = bg;
    g.fillRect(0, 0, width, height);
    g.fillStyle = color;
    let size = px;
    g.font = `bold ${size}px sans-serif`;
    while (size > 12 && g.measureText(t).width > width * 0.92) g.font = `bold ${(size -= 4)}px sans-serif`;
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    g.fillText(t, width / 2, height / 2);
    texture.needsUpdate = true;
  };
  draw(text);
  return { texture, draw };
}

export class Panel {
  constructor() {
    this.group = new THREE.Group();
    this.group.name = 'panel';
    this.buttons = [];
    this.raycaster = new THREE.Raycaster();
    // HUD text
    this.hudCanvas = document.createElement('canvas');
    this.hudCanvas.width = 1024;
    this.hudCanvas.height = 384;
    this.hudTexture = new THREE.CanvasTexture(this.hudCanvas);
    const hud = new THREE.Mesh(new THREE.PlaneGeometry(0.4, 0.15),
      new THREE.MeshBasicMaterial({ map: this.hudTexture, transparent: true }));
    hud.position.set(0, 0.13, 0);
    this.group.add(hud);
    this.hudLines = [];
  }

  /** Adds a button (metres, in the panel's plane); `onPress` runs on a press while enabled. */
  addButton(id, text, { x, y, w, h, color, onPress }) {
    const label = labelTexture(text, Math.round(w * 2000), Math.round(h * 2000), color);
    const mesh = new THREE.Mesh(new THREE.BoxGeometry(w, h, 0.01),
      new THREE.MeshBasicMaterial({ map: label.texture }));
    mesh.position.set(x, y, 0);
    mesh.name = `button:${id}`;
    this.group.add(mesh);
    const button = { id, text, mesh, w, h, color, label, onPress, enabled: true };
    this.buttons.push(button);
    return button;
  }

  setEnabled(id, enabled, text) {
    const b = this.buttons.find((x) => x.id === id);
    if (!b || (b.enabled === enabled && (text === undefined || text === b.text))) return;
    b.enabled = enabled;
    if (text !== undefined) b.text = text;
    b.label.draw(b.text, enabled ? b.color : '#555555');
  }

  /** The button a pinch point touches (within 2 cm of its face), or null. */
  buttonAt(worldPoint) {
    this.group.updateMatrixWorld(true);
    const local = this.group.worldToLocal(worldPoint.clone());
    const tol = 0.02;
    for (const b of this.buttons) {
      const d = local.clone().sub(b.mesh.position);
      if (Math.abs(d.x) < b.w / 2 + tol && Math.abs(d.y) < b.h / 2 + tol && Math.abs(d.z) < 0.04) return b;
    }
    return null;
  }

  /** The button a target ray (a Matrix4 pointing down its -z) hits, or null. */
  buttonOnRay(rayMatrix) {
    const origin = new THREE.Vector3().setFromMatrixPosition(rayMatrix);
    const dir = new THREE.Vector3(0, 0, -1).transformDirection(rayMatrix);
    this.raycaster.set(origin, dir);
    const hits = this.raycaster.intersectObjects(this.buttons.map((b) => b.mesh), false);
    return hits.length ? this.buttons.find((b) => b.mesh === hits[0].object) : null;
  }

  press(button) {
    if (button && button.enabled) button.onPress();
  }

  /** Redraws the HUD when its lines changed. */
  setHud(lines) {
    if (lines.join('\n') === this.hudLines.join('\n')) return;
    this.hudLines = lines;
    const g = this.hudCanvas.getContext('2d');
    g.fillStyle = 'rgba(10,12,16,0.8)';
    g.fillRect(0, 0, this.hudCanvas.width, this.hudCanvas.height);
    g.fillStyle = '#ffffff';
    g.font = '40px sans-serif';
    g.textBaseline = 'top';
    lines.forEach((line, i) => g.fillText(line, 24, 20 + i * 58, this.hudCanvas.width - 48));
    this.hudTexture.needsUpdate = true;
  }

  /** Puts the panel 0.5 m in front of the viewer, low and to the left (clear of the robot), facing them. */
  placeInFrontOf(viewerMatrix) {
    const eye = new THREE.Vector3().setFromMatrixPosition(viewerMatrix);
    const fwd = new THREE.Vector3(0, 0, -1).transformDirection(viewerMatrix);
    fwd.y = 0;
    if (fwd.lengthSq() < 1e-6) fwd.set(0, 0, -1);
    fwd.normalize();
    const left = new THREE.Vector3(fwd.z, 0, -fwd.x); // fwd turned 90° about +y
    this.group.position.copy(eye).addScaledVector(fwd, 0.5).addScaledVector(left, 0.32)
      .add(new THREE.Vector3(0, -0.3, 0));
    this.group.lookAt(eye.x, this.group.position.y, eye.z);
  }
}
