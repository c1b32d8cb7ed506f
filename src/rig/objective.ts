/**
 * The 6-dim objective o = [type, arm, a1, a2, a3, t/N] (the paper's Table 1; docs/contract.md,
 * "Encodings"): point carries the unit vector from the pointing shoulder's rest position to the
 * target, wave its exaggeration three times; t runs 1..N.
 */
import { bodyTargetProblem } from './bodyTarget.ts';
import { fkRig } from './fk.ts';
import type { Rig } from './rig.ts';

export const OBJECTIVE_SIZE = 6;
export type Arm = 'left' | 'right';

export type Gesture =
  | { type: 'point'; target: ArrayLike<number>; arm: Arm }
  | { type: 'wave'; exaggeration: number; arm: Arm };
/** The two behaviours: 'point' (objective type 1) and 'wave' (type 2). */
export type GestureType = Gesture['type'];

function checkArm(arm: unknown): asserts arm is Arm {
  if (arm !== 'left' && arm !== 'right')
    throw new Error(`arm must be 'left' or 'right', not ${JSON.stringify(arm)}`);
}

function checkFrames(frames: number): void {
  if (!Number.isInteger(frames) || frames < 1)
    throw new Error(`frames must be a positive integer, not ${frames}`);
}

/** Where the pointing arm's shoulder joint sits in the neutral pose (root frame). */
export function shoulderRestPosition(rig: Rig, arm: Arm): Float64Array {
  checkArm(arm);
  const j = rig.pointingArm[arm];
  return fkRig(rig, rig.neutral).positions.slice(j * 3, j * 3 + 3);
}

/** Unit vector from the pointing shoulder's rest position to the target. */
export function pointDirection(rig: Rig, target: ArrayLike<number>, arm: Arm): Float64Array {
  checkArm(arm);
  if (target.length !== 3 || !Array.from(target).every(Number.isFinite)) {
    throw new Error(
      `target must be three finite numbers, not ${JSON.stringify(Array.from(target))}`,
    );
  }
  const s = shoulderRestPosition(rig, arm);
  const d = Float64Array.from([target[0] - s[0], target[1] - s[1], target[2] - s[2]]);
  const n = Math.hypot(d[0], d[1], d[2]);
  if (n < 1e-3) throw new Error('target is at the shoulder: no direction to point in');
  return d.map((c) => c / n);
}

/** The three attribute numbers and the type and arm codes of a gesture. */
export function gestureHead(rig: Rig, gesture: Gesture): Float64Array {
  checkArm(gesture.arm);
  const head = new Float64Array(5);
  head[0] = rig.typeCode[gesture.type];
  head[1] = rig.armCode[gesture.arm];
  if (gesture.type === 'point') {
    head.set(pointDirection(rig, gesture.target, gesture.arm), 2);
    const onBody = bodyTargetProblem(rig, gesture.target);
    if (onBody) throw new Error(`point: ${onBody}`);
  } else if (gesture.type === 'wave') {
    const e = gesture.exaggeration;
    if (!Number.isFinite(e) || e < 0 || e > 1)
      throw new Error(`exaggeration must be a number in [0, 1], not ${e}`);
    head.fill(e, 2, 5);
  } else {
    throw new Error(`unknown gesture type ${JSON.stringify((gesture as { type: unknown }).type)}`);
  }
  return head;
}

/** The objective at step t (1..N), written to out[o..o+6]. */
export function objectiveAt(
  head: ArrayLike<number>,
  t: number,
  frames: number,
  out: Float64Array | Float32Array,
  o = 0,
): void {
  for (let k = 0; k < 5; k++) out[o + k] = head[k];
  out[o + 5] = t / frames;
}

/** The whole objective sequence [N * 6]. */
export function objectiveSequence(rig: Rig, gesture: Gesture, frames: number): Float64Array {
  checkFrames(frames);
  const head = gestureHead(rig, gesture);
  const out = new Float64Array(frames * OBJECTIVE_SIZE);
  for (let t = 1; t <= frames; t++) objectiveAt(head, t, frames, out, (t - 1) * OBJECTIVE_SIZE);
  return out;
}
