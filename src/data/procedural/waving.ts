/**
 * Procedural waving with the left arm (the right arm is its mirror): the arm rises to the side
 * with the forearm up and the palm forward, the forearm and wrist oscillate 2 to 5 times, the
 * torso sways, and the arm lowers. Exaggeration e in [0, 1] raises the hand and widens and
 * quickens the oscillation.
 */
import { fkRig } from '../../rig/fk.ts';
import { blendPoses, neutralPose, rotateLocal, setDelta } from '../../rig/pose.ts';
import { exp, inv, mul } from '../../rig/quat.ts';
import type { Rig } from '../../rig/rig.ts';
import type { SeededRandom } from '../random.ts';
import { minimumJerk } from './profiles.ts';

export interface WavingStyle {
  lead: number;
  raise: number;
  lower: number;
  tail: number;
  oscillations: number;
  /** Random parts of elevation, amplitude and tempo, added to what e gives. */
  elevationJitter: number;
  amplitudeJitter: number;
  tempoJitter: number;
  wristShare: number;
  wristLag: number;
  swayGain: number;
  elbowFlex: number;
}

export function drawWavingStyle(rng: SeededRandom): WavingStyle {
  return {
    lead: rng.uniform(0.2, 0.35),
    raise: rng.uniform(0.5, 0.7),
    lower: rng.uniform(0.6, 0.8),
    tail: rng.uniform(0.15, 0.3),
    oscillations: rng.int(2, 5),
    elevationJitter: rng.uniform(-0.06, 0.06),
    amplitudeJitter: rng.uniform(-0.04, 0.04),
    tempoJitter: rng.uniform(-0.15, 0.15),
    wristShare: rng.uniform(0.4, 0.7),
    wristLag: rng.uniform(0.4, 0.9),
    swayGain: rng.uniform(0.5, 1.0),
    elbowFlex: rng.uniform(1.6, 1.9),
  };
}

const deg = Math.PI / 180;

/** What exaggeration e gives: upper-arm elevation (rad), oscillation amplitude (rad), tempo (Hz). */
export function waveShape(
  e: number,
  style: WavingStyle,
): { elevation: number; amplitude: number; tempo: number } {
  return {
    elevation: (-30 + 60 * e) * deg + style.elevationJitter,
    amplitude: (12 + 28 * e) * deg + style.amplitudeJitter,
    tempo: 1.6 + 1.0 * e + style.tempoJitter,
  };
}

/** The raised pose, before oscillation: upper arm out and up, forearm up, palm forward. */
export function wavePose(rig: Rig, e: number, style: WavingStyle): Float64Array {
  const pose = neutralPose(rig);
  const { elevation } = waveShape(e, style);
  setDelta(rig, pose, rig.index('LeftShoulder'), [0, 0, 0.15 + 0.2 * e]);
  for (const name of ['Spine', 'Spine1', 'Spine2'])
    setDelta(rig, pose, rig.index(name), [0, 0, (-0.03 * e) / 3]);
  // Arm global rotation: twist the T-pose arm -90 degrees about its length (palm forward,
  // elbow hinge forward), then raise it about Z; expressed in the collar's frame.
  const want = new Float64Array(4),
    twist = new Float64Array(4),
    parent = new Float64Array(4);
  exp(want, 0, [0, 0, elevation], 0);
  exp(twist, 0, [-Math.PI / 2, 0, 0], 0);
  mul(want, 0, want, 0, twist, 0);
  const fk = fkRig(rig, pose);
  inv(parent, 0, fk.rotations, rig.index('LeftShoulder') * 4);
  const arm = rig.index('LeftArm');
  mul(pose, arm * 4, parent, 0, want, 0);
  // Forearm up: flexion about the elbow hinge (local -Y).
  const forearm = rig.index('LeftForeArm');
  exp(pose, forearm * 4, [0, -style.elbowFlex, 0], 0);
  return pose;
}

/** The frames [J * 4] of a left-arm wave with exaggeration e. */
export function wavingFrames(
  rig: Rig,
  e: number,
  style: WavingStyle,
  breath: number,
): Float64Array[] {
  const rest = neutralPose(rig);
  const up = wavePose(rig, e, style);
  const { amplitude, tempo } = waveShape(e, style);
  const fps = rig.fps;
  const n = (s: number) => Math.max(1, Math.round(s * fps));
  const [lead, raise, lower, tail] = [n(style.lead), n(style.raise), n(style.lower), n(style.tail)];
  const wave = n(style.oscillations / tempo);
  const total = lead + raise + wave + lower + tail;
  const forearm = rig.index('LeftForeArm'),
    hand = rig.index('LeftHand');
  const frames: Float64Array[] = [];
  for (let f = 0; f < total; f++) {
    const t = f - lead;
    const s =
      t <= 0
        ? 0
        : t < raise
          ? minimumJerk(t / raise)
          : t < raise + wave
            ? 1
            : 1 - minimumJerk((t - raise - wave) / lower);
    const pose = Float64Array.from(rest);
    blendPoses(rest, up, s, pose);
    // Oscillation starts as the hand arrives and fades as it leaves (smooth envelope).
    const tw = (t - raise * 0.7) / fps;
    const span = (wave + raise * 0.5) / fps;
    const ramp = Math.min(0.35, span / 3);
    const envelope = minimumJerk(tw / ramp) * minimumJerk((span - tw) / ramp);
    const phase = 2 * Math.PI * tempo * tw;
    const swing = amplitude * envelope * Math.sin(phase);
    const wrist = amplitude * style.wristShare * envelope * Math.sin(phase - style.wristLag);
    rotateLocal(pose, forearm, [0, swing, 0]);
    rotateLocal(pose, hand, [0, wrist, 0]);
    rotateLocal(pose, rig.index('Spine2'), [
      0,
      0,
      0.02 * style.swayGain * (0.3 + e) * envelope * Math.sin(phase - 0.5),
    ]);
    const b = breath * Math.sin((2 * Math.PI * f) / (fps * 3.5));
    rotateLocal(pose, rig.index('Spine1'), [b, 0, 0]);
    frames.push(pose);
  }
  return frames;
}
