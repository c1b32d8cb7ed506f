/**
 * Aims a pointing arm: finds the upper arm's rotation (a delta from its current local rotation)
 * that makes the hand's direction (wrist to index base, or another ray on the arm such as the
 * visible finger, index base to tip) point at a target from the ray's end.
 * Damped least squares over the 3-vector of the delta, with a numerical Jacobian: the chain is
 * short and FK is cheap, so this is simpler and more robust than an analytic solution that must
 * account for the collar, torso and elbow poses the caller has already set.
 */
import { fkRig, createPoseBuffers } from './fk.ts';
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

function handError(
  rig: Rig,
  pose: Float64Array,
  side: 'Left' | 'Right',
  target: ArrayLike<number>,
  out: Float64Array,
  buffers = createPoseBuffers(rig.joints.length),
  ray: AimRay = HAND_RAY,
): number {
  const p = fkRig(rig, pose, buffers).positions;
  const w = rig.index(`${side}${ray[0]}`) * 3,
    i = rig.index(`${side}${ray[1]}`) * 3;
  const h = [p[i] - p[w], p[i + 1] - p[w + 1], p[i + 2] - p[w + 2]];
  const t = [target[0] - p[i], target[1] - p[i + 1], target[2] - p[i + 2]];
  const nh = Math.hypot(...h),
    nt = Math.hypot(...t);
  for (let c = 0; c < 3; c++) out[c] = h[c] / nh - t[c] / nt;
  const cos = (h[0] * t[0] + h[1] * t[1] + h[2] * t[2]) / (nh * nt);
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
  const buffers = createPoseBuffers(rig.joints.length);
  const r = new Float64Array(3),
    rp = new Float64Array(3);
  const jac = new Float64Array(9);
  const trial = new Float64Array(pose.length);
  const step = new Float64Array(3);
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
    const a = new Float64Array(9),
      b = new Float64Array(3);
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
    solve3(a, b, step);
    // Cap the step: the linearisation only holds for small rotations.
    const norm = Math.hypot(step[0], step[1], step[2]);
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
  buffers: ReturnType<typeof createPoseBuffers>,
  end: string,
): void {
  const fk = fkRig(rig, pose, buffers);
  const p = fk.positions;
  const j = joint * 3,
    i = rig.index(`${side}${end}`) * 3;
  const u = [p[i] - p[j], p[i + 1] - p[j + 1], p[i + 2] - p[j + 2]];
  const w = [target[0] - p[j], target[1] - p[j + 1], target[2] - p[j + 2]];
  const nu = Math.hypot(...u),
    nw = Math.hypot(...w);
  const axis = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
  const s = Math.hypot(...axis);
  if (s < 1e-9) return;
  const angle = Math.atan2(s / (nu * nw), (u[0] * w[0] + u[1] * w[1] + u[2] * w[2]) / (nu * nw));
  // The world-axis rotation, expressed in the joint's own frame: g^-1 (axis) g.
  const g = fk.rotations.subarray(joint * 4, joint * 4 + 4);
  const gi = new Float64Array(4);
  inv(gi, 0, g, 0);
  const local = new Float64Array(3);
  mulVec(
    local,
    0,
    gi,
    0,
    axis.map((c) => (c / s) * angle),
    0,
  );
  rotateLocal(pose, joint, local);
}

/** Solves the 3x3 system a x = b by Cramer's rule. */
function solve3(a: Float64Array, b: Float64Array, x: Float64Array): void {
  const det = (m: ArrayLike<number>) =>
    m[0] * (m[4] * m[8] - m[5] * m[7]) -
    m[1] * (m[3] * m[8] - m[5] * m[6]) +
    m[2] * (m[3] * m[7] - m[4] * m[6]);
  const d = det(a);
  for (let k = 0; k < 3; k++) {
    const m = Float64Array.from(a);
    for (let r = 0; r < 3; r++) m[r * 3 + k] = b[r];
    x[k] = det(m) / d;
  }
}
