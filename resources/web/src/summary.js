// What the status line and the HUD say about the robot's place in this headset's world: a run
// of this headset's in progress, else the workstation's word (`state.placement`, PROTOCOL.md).

export const fmt = (v, digits) => (Number.isFinite(v) ? v.toFixed(digits) : '–');

export function gateText(gate) {
  if (gate === undefined || gate === null) return 'n/a';
  if (typeof gate === 'string') return gate;
  if (typeof gate === 'boolean') return gate ? 'passed' : 'failed';
  if (typeof gate === 'object') {
    const verdict = gate.verdict ?? gate.result ?? (gate.passed ?? gate.ok ?? gate.accepted);
    const reason = gate.reason ? ` (${gate.reason})` : '';
    if (typeof verdict === 'boolean') return (verdict ? 'passed' : 'failed') + reason;
    if (verdict !== undefined) return String(verdict) + reason;
    return JSON.stringify(gate);
  }
  return String(gate);
}

const rmsText = (r) => (Number.isFinite(r?.rms_mm) ? `, RMS ${fmt(r.rms_mm, 1)} mm` : '');

/** The last drift check's figure, when the state carries one: ", map drift 2 mm / 0.1°". */
const driftText = (state) => (Number.isFinite(state?.drift_mm)
  ? `, map drift ${fmt(state.drift_mm, 0)} mm / ${fmt(state.drift_deg, 1)}°` : '');

/**
 * One line: `registration` is the last `registration` message, `state` the last `state`,
 * `uploading` the upload's progress text (or null), `placedByWelcome` whether the welcome
 * carried a placement (used before the first state).
 */
export function registrationSummary({ registration: r = null, state = null, uploading = null, placedByWelcome = false } = {}) {
  if (uploading) return uploading;
  switch (r?.status) {
    case 'running': return `running ${Math.round((r.progress ?? 0) * 100)} %`;
    case 'done': return `done, RMS ${fmt(r.rms_mm, 1)} mm, gate ${gateText(r.gate)} (not accepted yet)`;
    case 'rejected': return `rejected${r.gate ? `: ${gateText(r.gate)}` : ''}${r.advice ? `; ${r.advice}` : ''}`;
    default: break;
  }
  switch (state?.placement) {
    case 'accepted':
      // accepted here (this headset's run, its RMS known), or at the workstation
      return (r?.status === 'accepted' ? `accepted${rmsText(r)}` : 'registered at the workstation') + driftText(state);
    case 'manual': return 'placed by hand at the workstation';
    case 'unverified': return 'restored from a cell file, not verified: register again';
    case 'stale':
      return `stale: ${r?.status === 'stale' && Number.isFinite(r.drift_mm) && r.message ? r.message : 'the headset relocalised; register again'}`;
    case 'none': return 'none yet';
    default: break;
  }
  // before the first state: the registration message or the welcome alone
  if (r?.status === 'accepted') return `accepted${rmsText(r)}`;
  if (r?.status === 'stale') return 'stale: the headset relocalised; register again';
  return placedByWelcome ? 'placed by the workstation' : 'none yet';
}
