/**
 * Procedural pointing on the canonical rig, with the left arm (the right arm is its mirror):
 * a bell-shaped (minimum-jerk) reach with a slight overshoot and settle, elbow flexion in transit,
 * collar rise for high targets, torso lean and twist towards the target, gaze leading the hand,
 * a hold, and a return to rest. Each clip draws its own timing and style.
 */
import { aimArm } from '../../rig/aim.ts';
import { fkRig } from '../../rig/fk.ts';
import { blendPoses, neutralPose, rotateLocal, setDelta } from '../../rig/pose.ts';
import { exp, inv, log, mul } from '../../rig/quat.ts';
import type { Rig } from '../../rig/rig.ts';
import type { SeededRandom } from '../random.ts';
import { bump, minimumJerk, reachWithOvershoot } from './profiles.ts';

export interface PointingStyle {
  lead: number;
  reach: number;
  hold: number;
  back: number;
  tail: number;
  overshoot: number;
  settle: number;
  transitFlex: number;
  elbowBend: number;
  twistGain: number;
  leanGain: number;
  collarGain: number;
  gazeLead: number;
  headShare: number;
}

export function drawPointingStyle(rng: SeededRandom): PointingStyle {
  return {
    lead: rng.uniform(0.2, 0.35),
    reach: rng.uniform(0.55, 0.75),
    hold: rng.uniform(0.5, 0.8),
    back: rng.uniform(0.6, 0.8),
    tail: rng.uniform(0.15, 0.3),
    overshoot: rng.uniform(0.02, 0.06),
    settle: rng.uniform(0.2, 0.3),
    transitFlex: rng.uniform(0.2, 0.35),
    elbowBend: rng.uniform(0.05, 0.18),
    twistGain: rng.uniform(0.2, 0.3),
    leanGain: rng.uniform(0.08, 0.15),
    collarGain: rng.uniform(0.2, 0.35),
    gazeLead: rng.uniform(0.08, 0.15),
    headShare: rng.uniform(0.55, 0.7),
  };
}

const SPINE = ['Spine', 'Spine1', 'Spine2'];
const CURLED_FINGERS = ['Middle', 'Ring', 'Pinky'];
/** Flexion (rad) of the three segments of a curled finger, base to tip. */
const FINGER_CURL = [1.3, 1.5, 0.9];

/** The pose at the apex of a left-arm point at `target` (root frame). */
export function pointingApex(
  rig: Rig,
  target: ArrayLike<number>,
  style: PointingStyle,
): { pose: Float64Array; errorDeg: number } {
  const pose = neutralPose(rig);
  const shoulder = fkRig(rig, pose).positions.slice(
    rig.index('LeftArm') * 3,
    rig.index('LeftArm') * 3 + 3,
  );
  const d = [target[0] - shoulder[0], target[1] - shoulder[1], target[2] - shoulder[2]];
  const azimuth = Math.atan2(d[0], d[2]);
  const elevation = Math.atan2(d[1], Math.hypot(d[0], d[2]));
  // Torso: twist about Y towards the target and a lean along the pointing direction.
  for (const name of SPINE) {
    setDelta(rig, pose, rig.index(name), [
      (-style.leanGain * elevation) / 3,
      (style.twistGain * azimuth) / 3,
      0,
    ]);
  }
  // Collar rise for high targets (about +Z lifts the left collar).
  setDelta(rig, pose, rig.index('LeftShoulder'), [0, 0, style.collarGain * Math.max(0, elevation)]);
  // Elbow slightly bent, more for a near target so the finger stops short of it; index straight.
  const reach = Math.hypot(d[0], d[1], d[2]);
  setDelta(rig, pose, rig.index('LeftForeArm'), [
    0,
    -Math.max(style.elbowBend, elbowFlexForReach(rig, reach - 0.3)),
    0,
  ]);
  // The pointing hand: middle, ring and little fingers curl towards the palm, the index stays
  // straight (about -Z curls a left finger in the rig's frames).
  for (const finger of CURLED_FINGERS)
    FINGER_CURL.forEach((angle, k) =>
      setDelta(rig, pose, rig.index(`LeftHand${finger}${k + 1}`), [0, 0, -angle]),
    );
  setDelta(rig, pose, rig.index('LeftHandThumb2'), [0, 0, -0.35]);
  lookAt(rig, pose, target, style.headShare);
  const { errorDeg } = aimArm(rig, pose, 'Left', rig.index('LeftArm'), target);
  return { pose, errorDeg };
}

/** Elbow flexion (rad) that puts the index base `reach` metres from the shoulder (law of cosines). */
function elbowFlexForReach(rig: Rig, reach: number): number {
  const len = (a: string, b: string) => {
    const p = fkRig(rig, rig.neutral).positions;
    const i = rig.index(a) * 3,
      j = rig.index(b) * 3;
    return Math.hypot(p[i] - p[j], p[i + 1] - p[j + 1], p[i + 2] - p[j + 2]);
  };
  const upper = len('LeftArm', 'LeftForeArm');
  const lower = len('LeftForeArm', 'LeftHand') + len('LeftHand', 'LeftHandIndex1');
  const r = Math.min(upper + lower - 1e-3, Math.max(Math.abs(upper - lower) + 0.05, reach));
  const interior = Math.acos((upper * upper + lower * lower - r * r) / (2 * upper * lower));
  return Math.PI - interior;
}

/** Neck and head turn the eyes' forward axis (+Z) towards the target, split by `headShare`. */
function lookAt(rig: Rig, pose: Float64Array, target: ArrayLike<number>, headShare: number): void {
  const fk = fkRig(rig, pose);
  const h = rig.index('Head') * 3;
  const dx = target[0] - fk.positions[h],
    dy = target[1] - fk.positions[h + 1],
    dz = target[2] - fk.positions[h + 2];
  const yaw = Math.atan2(dx, dz);
  const pitch = Math.atan2(dy, Math.hypot(dx, dz));
  const want = new Float64Array(4),
    parent = new Float64Array(4),
    delta = new Float64Array(4),
    v = new Float64Array(3);
  exp(want, 0, [0, yaw, 0], 0);
  const pitchQ = new Float64Array(4);
  exp(pitchQ, 0, [-pitch, 0, 0], 0);
  mul(want, 0, want, 0, pitchQ, 0);
  inv(parent, 0, fk.rotations, rig.index('Spine2') * 4);
  mul(delta, 0, parent, 0, want, 0);
  log(v, 0, delta, 0);
  const neck = rig.index('Neck'),
    head = rig.index('Head');
  setDelta(rig, pose, neck, [
    v[0] * (1 - headShare),
    v[1] * (1 - headShare),
    v[2] * (1 - headShare),
  ]);
  setDelta(rig, pose, head, [v[0] * headShare, v[1] * headShare, v[2] * headShare]);
}

const ARM_CHAIN = ['LeftArm', 'LeftForeArm', 'LeftHand', 'LeftHandIndex1'];
const BODY = ['Spine', 'Spine1', 'Spine2', 'LeftShoulder'];
const GAZE = ['Neck', 'Head'];
const HAND = [
  ...CURLED_FINGERS.flatMap((f) => [1, 2, 3].map((k) => `LeftHand${f}${k}`)),
  'LeftHandThumb2',
];

/** The frames [J * 4] of a left-arm point at `target`, at the rig's frame rate. */
export function pointingFrames(
  rig: Rig,
  target: ArrayLike<number>,
  style: PointingStyle,
  breath: number,
): Float64Array[] {
  const { pose: apex } = pointingApex(rig, target, style);
  const rest = neutralPose(rig);
  const fps = rig.fps;
  const n = (s: number) => Math.max(1, Math.round(s * fps));
  const [lead, reach, hold, back, tail] = [
    n(style.lead),
    n(style.reach),
    n(style.hold),
    n(style.back),
    n(style.tail),
  ];
  const total = lead + reach + hold + back + tail;
  const idx = (names: string[]) => names.map((x) => rig.index(x));
  const arm = idx(ARM_CHAIN),
    body = idx(BODY),
    gaze = idx(GAZE),
    hand = idx(HAND);
  const forearm = rig.index('LeftForeArm');
  const frames: Float64Array[] = [];
  for (let f = 0; f < total; f++) {
    const t = f - lead;
    // Progress through the outward (reach) and return phases; gaze runs ahead of the hand.
    const out = (tt: number) => (tt <= 0 ? 0 : tt >= reach ? 1 : tt / reach);
    const ret = (tt: number) => (tt <= reach + hold ? 0 : Math.min(1, (tt - reach - hold) / back));
    const armS =
      t < reach + hold
        ? t < reach
          ? reachWithOvershoot(out(t), style.overshoot, style.settle)
          : 1
        : 1 - minimumJerk(ret(t));
    const lag = 0.12 * reach;
    const bodyS = minimumJerk(out(t - lag)) * (1 - minimumJerk(ret(t - lag * 0.5)));
    const lead_ = style.gazeLead * fps;
    const gazeS = minimumJerk(out(t + lead_)) * (1 - minimumJerk(ret(t + lead_ * 0.5)));
    const pose = Float64Array.from(rest);
    blendPoses(rest, apex, armS, pose, arm);
    blendPoses(rest, apex, bodyS, pose, body);
    blendPoses(rest, apex, gazeS, pose, gaze);
    blendPoses(rest, apex, Math.min(1, Math.max(0, armS)), pose, hand);
    // The elbow folds in transit, out and back.
    const fold = style.transitFlex * (bump(Math.sqrt(out(t))) + bump(ret(t) ** 2));
    rotateLocal(pose, forearm, [0, -fold, 0]);
    // Breathing: a slow, small spine motion so the rest phases are not frozen.
    const b = breath * Math.sin((2 * Math.PI * f) / (fps * 3.5));
    rotateLocal(pose, rig.index('Spine1'), [b, 0, 0]);
    frames.push(pose);
  }
  return frames;
}
