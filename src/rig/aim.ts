/**
 * Aims a pointing arm: finds the upper arm's rotation (a delta from its current local rotation)
 * that makes the hand's direction (wrist to index base, or another ray on the arm such as the
 * visible finger, index base to tip) point at a target from the ray's end.
 * Damped least squares over the 3-vector of the delta, with a numerical Jacobian: the chain is
 * short and FK is cheap, so this is simpler and more robust than an analytic solution that must
 * account for the collar, torso and elbow poses the caller has already set.
 */
import { fkRig, createPoseBuffers, type PoseBuffers } from './fk.ts';
import { hypot3 } from './hypot.ts';
import { rotateLocal } from './pose.ts';
import { inv, mulVec } from './quat.ts';
import type { Rig } from './rig.ts';

export interface AimResult {
  /** Remaining angle between the hand direction and the target direction, degrees. */
  errorDeg: number;
  iterations: number;
}

/** The joints (without side) whose line is aimed: from, to. */
export type AimRay = readonly [string, string];
export const HAND_RAY: AimRay = ['Hand', 'HandIndex1'];

/** Buffers of one aim, reused from call to call (aimArm runs at every step of an aimed point). */
interface AimScratch {
  buffers: PoseBuffers;
  r: Float64Array;
  rp: Float64Array;
  jac: Float64Array;
  trial: Float64Array;
  step: Float64Array;
  a: Float64Array;
  b: Float64Array;
  m: Float64Array;
  v: Float64Array;
  gi: Float64Array;
  local: Float64Array;
}
const scratchByRig = new WeakMap<Rig, AimScratch>();

function scratchFor(rig: Rig, poseSize: number): AimScratch {
  let s = scratchByRig.get(rig);
  if (!s || s.trial.length !== poseSize) {
    s = {
      buffers: createPoseBuffers(rig.joints.length),
      r: new Float64Array(3),
      rp: new Float64Array(3),
      jac: new Float64Array(9),
      trial: new Float64Array(poseSize),
      step: new Float64Array(3),
      a: new Float64Array(9),
      b: new Float64Array(3),
      m: new Float64Array(9),
      v: new Float64Array(3),
      gi: new Float64Array(4),
      local: new Float64Array(3),
    };
    scratchByRig.set(rig, s);
  }
  return s;
}

/** The joint indices of a ray's ends, by rig and side, looked up once (no name built per step). */
const rayJoints = new WeakMap<Rig, Record<'Left' | 'Right', Map<string, number>>>();
function jointOf(rig: Rig, side: 'Left' | 'Right', name: string): number {
  let sides = rayJoints.get(rig);
  if (!sides) rayJoints.set(rig, (sides = { Left: new Map(), Right: new Map() }));
  let j = sides[side].get(name);
  if (j === undefined) sides[side].set(name, (j = rig.index(`${side}${name}`)));
  return j;
}

function handError(
  rig: Rig,
  pose: Float64Array,
  side: 'Left' | 'Right',
  target: ArrayLike<number>,
  out: Float64Array,
  buffers: PoseBuffers,
  ray: AimRay = HAND_RAY,
): number {
  const p = fkRig(rig, pose, buffers).positions;
  const w = jointOf(rig, side, ray[0]) * 3,
    i = jointOf(rig, side, ray[1]) * 3;
  const h0 = p[i] - p[w],
    h1 = p[i + 1] - p[w + 1],
    h2 = p[i + 2] - p[w + 2];
  const t0 = target[0] - p[i],
    t1 = target[1] - p[i + 1],
    t2 = target[2] - p[i + 2];
  const nh = hypot3(h0, h1, h2),
    nt = hypot3(t0, t1, t2);
  out[0] = h0 / nh - t0 / nt;
  out[1] = h1 / nh - t1 / nt;
  out[2] = h2 / nh - t2 / nt;
  const cos = (h0 * t0 + h1 * t1 + h2 * t2) / (nh * nt);
  return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
}

/** Rotates `joint` (in place, in `pose`) so the hand of `side` points at `target`. */
export function aimArm(
  rig: Rig,
  pose: Float64Array,
  side: 'Left' | 'Right',
  joint: number,
  target: ArrayLike<number>,
  maxIterations = 40,
  toleranceDeg = 0.05,
  ray: AimRay = HAND_RAY,
): AimResult {
  const { buffers, r, rp, jac, trial, step, a, b, m: cramer } = scratchFor(rig, pose.length);
  const eps = 1e-5;
  swingTowards(rig, pose, side, joint, target, buffers, ray[1]);
  let err = handError(rig, pose, side, target, r, buffers, ray);
  let it = 0;
  for (; it < maxIterations && err > toleranceDeg; it++) {
    for (let k = 0; k < 3; k++) {
      trial.set(pose);
      step.fill(0);
      step[k] = eps;
      rotateLocal(trial, joint, step);
      handError(rig, trial, side, target, rp, buffers, ray);
      for (let c = 0; c < 3; c++) jac[c * 3 + k] = (rp[c] - r[c]) / eps;
    }
    // (J^T J + lambda I) dx = -J^T r
    const lambda = 1e-3;
    for (let m = 0; m < 3; m++) {
      for (let n = 0; n < 3; n++) {
        let s = m === n ? lambda : 0;
        for (let c = 0; c < 3; c++) s += jac[c * 3 + m] * jac[c * 3 + n];
        a[m * 3 + n] = s;
      }
      let s = 0;
      for (let c = 0; c < 3; c++) s -= jac[c * 3 + m] * r[c];
      b[m] = s;
    }
    solve3(a, b, step, cramer);
    // Cap the step: the linearisation only holds for small rotations.
    const norm = hypot3(step[0], step[1], step[2]);
    if (norm > 0.3) for (let k = 0; k < 3; k++) step[k] *= 0.3 / norm;
    rotateLocal(pose, joint, step);
    err = handError(rig, pose, side, target, r, buffers, ray);
  }
  return { errorDeg: err, iterations: it };
}

/**
 * A first guess: swing the joint by the shortest arc that takes the joint-to-ray-end (index
 * base, or tip) direction onto the joint-to-target direction. Starting from a hanging arm, the hand points
 * away from a high target and the least-squares step alone would stall there.
 */
function swingTowards(
  rig: Rig,
  pose: Float64Array,
  side: 'Left' | 'Right',
  joint: number,
  target: ArrayLike<number>,
  buffers: PoseBuffers,
  end: string,
): void {
  const fk = fkRig(rig, pose, buffers);
  const p = fk.positions;
  const j = joint * 3,
    i = jointOf(rig, side, end) * 3;
  const u0 = p[i] - p[j],
    u1 = p[i + 1] - p[j + 1],
    u2 = p[i + 2] - p[j + 2];
  const w0 = target[0] - p[j],
    w1 = target[1] - p[j + 1],
    w2 = target[2] - p[j + 2];
  const nu = hypot3(u0, u1, u2),
    nw = hypot3(w0, w1, w2);
  const x = u1 * w2 - u2 * w1,
    y = u2 * w0 - u0 * w2,
    z = u0 * w1 - u1 * w0;
  const s = hypot3(x, y, z);
  if (s < 1e-9) return;
  const angle = Math.atan2(s / (nu * nw), (u0 * w0 + u1 * w1 + u2 * w2) / (nu * nw));
  // The world-axis rotation, expressed in the joint's own frame: g^-1 (axis) g.
  const { gi, v, local } = scratchFor(rig, pose.length);
  inv(gi, 0, fk.rotations, joint * 4);
  v[0] = (x / s) * angle;
  v[1] = (y / s) * angle;
  v[2] = (z / s) * angle;
  mulVec(local, 0, gi, 0, v, 0);
  rotateLocal(pose, joint, local);
}

/** The determinant of the 3x3 matrix m. */
const det3 = (m: ArrayLike<number>) =>
  m[0] * (m[4] * m[8] - m[5] * m[7]) -
  m[1] * (m[3] * m[8] - m[5] * m[6]) +
  m[2] * (m[3] * m[7] - m[4] * m[6]);

/** Solves the 3x3 system a x = b by Cramer's rule (`m` a 9-number scratch). */
function solve3(a: Float64Array, b: Float64Array, x: Float64Array, m: Float64Array): void {
  const d = det3(a);
  for (let k = 0; k < 3; k++) {
    m.set(a);
    for (let r = 0; r < 3; r++) m[r * 3 + k] = b[r];
    x[k] = det3(m) / d;
  }
}
