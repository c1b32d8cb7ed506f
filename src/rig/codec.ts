/**
 * The action codec: ACTION_SIZE numbers in [0, 1] to and from local rotations of the action joints.
 * Each joint's local rotation is neutral * exp(v), v the log-map delta in the joint's neutral
 * frame; each component of v maps linearly from [lo, hi] to [0, 1]. Components stay inside
 * (-pi, pi); encode(decode(a)) = a wherever the decoded delta is shorter than pi, which covers
 * every pose of the training data (as training/rlanimate/codec.py).
 */
import { exp, inv, log, mul, type Vec } from './quat.ts';
import type { Rig } from './rig.ts';

/** The action a: 3 log-map components for each of the rig's action joints (as sizes.py). */
export const ACTION_JOINT_COUNT = 15;
export const ACTION_SIZE = ACTION_JOINT_COUNT * 3;

export const MAX_COMPONENT = Math.PI - 1e-3;

export interface ActionCodec {
  /** Rig indices of the action joints. */
  readonly joints: Int32Array;
  /** [K * 4] neutral local rotations of the action joints. */
  readonly neutral: Float64Array;
  /** [K * 3 * 2] lo, hi per component. */
  readonly ranges: Float64Array;
  readonly size: number;
}

export function checkRanges(ranges: Vec): void {
  if (ranges.length % 6 !== 0)
    throw new Error(`action ranges: ${ranges.length} numbers is not 6 per joint`);
  for (let j = 0; j < ranges.length / 6; j++) {
    for (let c = 0; c < 3; c++) {
      const lo = ranges[j * 6 + c * 2],
        hi = ranges[j * 6 + c * 2 + 1];
      if (!Number.isFinite(lo) || !Number.isFinite(hi))
        throw new Error(`action ranges of joint ${j} must be finite numbers`);
      if (hi <= lo) throw new Error(`action range of joint ${j} has hi <= lo`);
      if (Math.abs(lo) > MAX_COMPONENT || Math.abs(hi) > MAX_COMPONENT) {
        throw new Error(`action ranges of joint ${j} reach past pi, outside the log map's domain`);
      }
    }
  }
}

export function createCodec(joints: Int32Array, neutral: Vec, ranges: Vec): ActionCodec {
  checkRanges(ranges);
  if (neutral.length !== joints.length * 4 || ranges.length !== joints.length * 6) {
    throw new Error(
      `action codec: ${joints.length} joints need ${joints.length * 4} neutral and ${joints.length * 6} range numbers`,
    );
  }
  return {
    joints,
    neutral: Float64Array.from(neutral),
    ranges: Float64Array.from(ranges),
    size: joints.length * 3,
  };
}

export function defaultCodec(rig: Rig): ActionCodec {
  const neutral = new Float64Array(rig.actionJoints.length * 4);
  rig.actionJoints.forEach((j, k) => neutral.set(rig.neutral.subarray(j * 4, j * 4 + 4), k * 4));
  return createCodec(rig.actionJoints, neutral, rig.defaultRanges);
}

const _v = new Float64Array(3);
const _q = new Float64Array(4);

/** Writes joint k's decoded local rotation to out[o..o+4]. */
function decodeJoint(codec: ActionCodec, action: Vec, k: number, out: Vec, o: number): void {
  const r = codec.ranges;
  for (let c = 0; c < 3; c++) {
    const lo = r[(k * 3 + c) * 2],
      hi = r[(k * 3 + c) * 2 + 1];
    _v[c] = lo + action[k * 3 + c] * (hi - lo);
  }
  exp(_q, 0, _v, 0);
  mul(out, o, codec.neutral, k * 4, _q, 0);
}

/** action [3K] in [0, 1] -> local rotations [K * 4] of the action joints. */
export function decodeAction(
  codec: ActionCodec,
  action: Vec,
  out: Vec = new Float64Array(codec.joints.length * 4),
): Vec {
  for (let k = 0; k < codec.joints.length; k++) decodeJoint(codec, action, k, out, k * 4);
  return out;
}

/** Writes joint k's action components, from its local rotation q[qi..qi+4], to out[3k..3k+3]. */
function encodeJoint(codec: ActionCodec, q: Vec, qi: number, k: number, out: Vec): void {
  const r = codec.ranges;
  inv(_q, 0, codec.neutral, k * 4);
  mul(_q, 0, _q, 0, q, qi);
  log(_v, 0, _q, 0);
  for (let c = 0; c < 3; c++) {
    const lo = r[(k * 3 + c) * 2],
      hi = r[(k * 3 + c) * 2 + 1];
    out[k * 3 + c] = (_v[c] - lo) / (hi - lo);
  }
}

/** Local rotations [K * 4] of the action joints -> action [3K] (not clamped). */
export function encodeAction(
  codec: ActionCodec,
  rotations: Vec,
  out: Vec = new Float64Array(codec.size),
): Vec {
  for (let k = 0; k < codec.joints.length; k++) encodeJoint(codec, rotations, k * 4, k, out);
  return out;
}

/** Full local pose [J * 4]: decoded action joints, neutral rotation everywhere else. */
export function poseFromAction(
  rig: Rig,
  codec: ActionCodec,
  action: Vec,
  out: Vec = new Float64Array(rig.joints.length * 4),
): Vec {
  for (let i = 0; i < rig.neutral.length; i++) out[i] = rig.neutral[i];
  setActionJoints(codec, action, out);
  return out;
}

/** Writes the decoded action joints into a full local pose [J * 4], leaving the others as they are. */
export function setActionJoints(codec: ActionCodec, action: Vec, pose: Vec): void {
  for (let k = 0; k < codec.joints.length; k++)
    decodeJoint(codec, action, k, pose, codec.joints[k] * 4);
}

/** A full local pose [J * 4] -> the action [3K] of its action joints (not clamped). */
export function encodePose(
  codec: ActionCodec,
  pose: Vec,
  out: Vec = new Float64Array(codec.size),
): Vec {
  for (let k = 0; k < codec.joints.length; k++)
    encodeJoint(codec, pose, codec.joints[k] * 4, k, out);
  return out;
}
