// Injected into the page before its own scripts (puppeteer evaluateOnNewDocument): IWER
// emulating a Meta Quest 3 with hands, optionally @iwer/sem with a synthetic environment.
// The tests drive the emulated device through window.__iwer.
import { XRDevice, metaQuest3, P_SPACE } from 'iwer';
import { SyntheticEnvironmentModule } from '@iwer/sem';

const device = new XRDevice(metaQuest3);
device.primaryInputMode = 'hand';
device.stereoEnabled = false;
device.installRuntime({ forceInstall: true });
// @iwer/sem only where a test asks for a synthetic environment: it costs frame rate
if (window.__HG_SEM) device.installSEM(SyntheticEnvironmentModule);

function jointOffset(hand, name) {
  const m = hand.inputSource.hand.get(name)[P_SPACE].offsetMatrix;
  return [m[12], m[13], m[14]];
}

window.__iwer = {
  device,
  /** Installs @iwer/sem mid-session (a test that needs the environment only later). */
  installSem() {
    if (!device.sem) device.installSEM(SyntheticEnvironmentModule);
  },
  /** Loads a SEM scene JSON (the synthetic environment with its triangle mesh). */
  loadEnvironment(json) {
    if (!device.sem) throw new Error('open the page with { sem: true } to load an environment');
    device.sem.loadEnvironment(json);
  },
  /** The pinch point's offset from the hand's position when fully pinched (identity rotation). */
  pinchOffset(handedness) {
    const hand = device.hands[handedness];
    const saved = hand.pinchValue;
    hand.setPinchValueImmediate(1);
    hand.updateHandPose();
    const a = jointOffset(hand, 'thumb-tip');
    const b = jointOffset(hand, 'index-finger-tip');
    hand.setPinchValueImmediate(saved);
    hand.updateHandPose();
    return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
  },
  /** Puts the hand's pinch point (with `pinchOffset`) at p, the hand unrotated. */
  setHand(handedness, position, pinch) {
    const hand = device.hands[handedness];
    hand.position.set(position[0], position[1], position[2]);
    hand.quaternion.set(0, 0, 0, 1);
    hand.setPinchValueImmediate(pinch);
  },
  /**
   * Resets the reference spaces as a relocalising headset does: IWER's recenter() moves the
   * origin under the head (none when the head is at x = z = 0 looking along −z) and the session
   * dispatches `reset` on its local(-floor) spaces at the next frame.
   */
  resetReferenceSpace() {
    device.recenter();
  },
  setHead(position, quaternion = [0, 0, 0, 1]) {
    device.position.set(position[0], position[1], position[2]);
    device.quaternion.set(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
  },
};
