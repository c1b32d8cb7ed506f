/**
 * Aims a pose's visible finger (index base to tip) at a target with the whole arm (upper arm,
 * forearm, hand), keeping the fingertip REACH_GAP_M short of the target: at a near
 * target the elbow bends and the hand stops short, as a person's does, instead of the straight
 * arm pushing the finger through it.
 *
 * Damped Gauss-Newton (Levenberg-Marquardt) on the log-map deltas of the three joints through
 * FK, with a forward-difference Jacobian; the residuals are the finger's miss, the fingertip
 * past the gap, and a small pull towards the pose's own rotations. The same solver, step for
 * step, as training/rlanimate/reaim.py (shared vectors: tests/fixtures/reach.json).
 */
import { fkRig, createPoseBuffers, type PoseBuffers } from './fk.ts';
import type { Arm } from './objective.ts';
import { exp, inv, log, mul, normalize } from './quat.ts';
import type { Rig } from './rig.ts';

/** The joints (without side) whose rotations the reach changes, shoulder outwards. */
export const REACH_JOINTS = ['Arm', 'ForeArm', 'Hand'] as const;
/** The gap (metres) the solver keeps between the fingertip and the target. */
export const REACH_GAP_M = 0.1;
/** The least gap a re-aimed clip may leave at any frame: the hand stops short, never through. */
export const REACH_MIN_GAP_M = 0.08;
/** Most a re-aimed clip's visible finger may miss its target by, degrees. */
export const REACH_MAX_ERROR_DEG = 2;
const STEPS = 20;
const MAX_STEP = 0.3; // radians
const EPS = 1e-5;
const N = 3 * REACH_JOINTS.length;
const PULL = 0.03;
const SHORT_WEIGHT = 3;

export interface ArmReach {
  /** The joints' deltas, [3 joints * 3] log map in each joint's own frame (pose[j] * exp(d)). */
  deltas: Float64Array;
  /** The visible finger's remaining miss, degrees. */
  errorDeg: number;
}

interface Chain {
  joints: number[];
  base: number;
  tip: number;
}

function chainOf(rig: Rig, arm: Arm): Chain {
  const side = arm === 'left' ? 'Left' : 'Right';
  return {
    joints: REACH_JOINTS.map((j) => rig.index(side + j)),
    base: rig.index(`${side}HandIndex1`),
    tip: rig.index(`${side}HandIndex4`),
  };
}

/** `pose` with `deltas` applied to the chain's joints, into `out`. */
export function applyReach(
  chain: readonly number[],
  pose: Float64Array,
  deltas: ArrayLike<number>,
  out: Float64Array,
  weight = 1,
): void {
  out.set(pose);
  const q = new Float64Array(4);
  const v = new Float64Array(3);
  chain.forEach((j, k) => {
    for (let c = 0; c < 3; c++) v[c] = weight * deltas[k * 3 + c];
    exp(q, 0, v, 0);
    mul(out, j * 4, pose, j * 4, q, 0);
    normalize(out, j * 4, out, j * 4);
  });
}

const unit = (x: number[]) => {
  const n = Math.hypot(x[0], x[1], x[2]);
  return [x[0] / n, x[1] / n, x[2] / n];
};

/** The visible finger's direction, the direction from its base to the target, and its tip. */
function fingerAt(
  rig: Rig,
  c: Chain,
  pose: Float64Array,
  deltas: Float64Array,
  target: ArrayLike<number>,
  trial: Float64Array,
  buffers: PoseBuffers,
): { finger: number[]; toTarget: number[]; tip: number[] } {
  applyReach(c.joints, pose, deltas, trial);
  const p = fkRig(rig, trial, buffers).positions;
  const at = (j: number) => [p[j * 3], p[j * 3 + 1], p[j * 3 + 2]];
  const base = at(c.base),
    tip = at(c.tip);
  return {
    finger: unit([tip[0] - base[0], tip[1] - base[1], tip[2] - base[2]]),
    toTarget: unit([target[0] - base[0], target[1] - base[1], target[2] - base[2]]),
    tip,
  };
}

function residuals(
  rig: Rig,
  c: Chain,
  pose: Float64Array,
  target: ArrayLike<number>,
  deltas: Float64Array,
  trial: Float64Array,
  buffers: PoseBuffers,
  gapM: number,
  out: Float64Array,
): void {
  const { finger, toTarget, tip } = fingerAt(rig, c, pose, deltas, target, trial, buffers);
  for (let k = 0; k < 3; k++) out[k] = finger[k] - toTarget[k];
  const gap = Math.hypot(target[0] - tip[0], target[1] - tip[1], target[2] - tip[2]);
  out[3] = SHORT_WEIGHT * Math.max(0, gapM - gap);
  for (let k = 0; k < N; k++) out[4 + k] = PULL * deltas[k];
}

/** Solves a x = b (n x n, row-major) by Gaussian elimination with partial pivoting. */
function solve(a: Float64Array, b: Float64Array, n: number): Float64Array {
  const m = Float64Array.from(a);
  const x = Float64Array.from(b);
  for (let col = 0; col < n; col++) {
    let pivot = col;
    for (let r = col + 1; r < n; r++)
      if (Math.abs(m[r * n + col]) > Math.abs(m[pivot * n + col])) pivot = r;
    if (pivot !== col) {
      for (let k = 0; k < n; k++) {
        const t = m[col * n + k];
        m[col * n + k] = m[pivot * n + k];
        m[pivot * n + k] = t;
      }
      [x[col], x[pivot]] = [x[pivot], x[col]];
    }
    for (let r = col + 1; r < n; r++) {
      const f = m[r * n + col] / m[col * n + col];
      for (let k = col; k < n; k++) m[r * n + k] -= f * m[col * n + k];
      x[r] -= f * x[col];
    }
  }
  for (let r = n - 1; r >= 0; r--) {
    let s = x[r];
    for (let k = r + 1; k < n; k++) s -= m[r * n + k] * x[k];
    x[r] = s / m[r * n + r];
  }
  return x;
}

const dot = (a: Float64Array) => a.reduce((s, v) => s + v * v, 0);

/**
 * The deltas that aim `pose`'s visible finger of `arm` at `target` (root frame, metres), the
 * fingertip `gapM` short of it.
 */
export function reachFor(
  rig: Rig,
  pose: Float64Array,
  arm: Arm,
  target: ArrayLike<number>,
  gapM = REACH_GAP_M,
): ArmReach {
  const c = chainOf(rig, arm);
  const buffers = createPoseBuffers(rig.joints.length);
  const trial = new Float64Array(pose.length);
  const rows = 4 + N;

  // Start from the upper arm turned so the shoulder-to-fingertip line meets the target.
  const start = fkRig(rig, pose, buffers);
  const p = start.positions;
  const s = c.joints[0] * 3,
    t = c.tip * 3;
  const u = unit([p[t] - p[s], p[t + 1] - p[s + 1], p[t + 2] - p[s + 2]]);
  const v = unit([target[0] - p[s], target[1] - p[s + 1], target[2] - p[s + 2]]);
  const axis = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  const angle = Math.atan2(Math.hypot(...axis), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
  const turn = new Float64Array(4);
  const scaled = Float64Array.from(unit(axis), (a) => a * angle);
  exp(turn, 0, Number.isFinite(scaled[0]) ? scaled : new Float64Array(3), 0);
  const armRotation = start.rotations.slice(c.joints[0] * 4, c.joints[0] * 4 + 4);
  const local = new Float64Array(4);
  inv(local, 0, armRotation, 0);
  mul(local, 0, local, 0, turn, 0);
  mul(local, 0, local, 0, armRotation, 0);
  let delta = new Float64Array(N);
  log(delta, 0, local, 0);

  const r0 = new Float64Array(rows);
  const rk = new Float64Array(rows);
  const jac = new Float64Array(rows * N);
  const normal = new Float64Array(N * N);
  const rhs = new Float64Array(N);
  const probe = new Float64Array(N);
  let damping = 1e-3;
  for (let it = 0; it < STEPS; it++) {
    residuals(rig, c, pose, target, delta, trial, buffers, gapM, r0);
    for (let k = 0; k < N; k++) {
      probe.set(delta);
      probe[k] += EPS;
      residuals(rig, c, pose, target, probe, trial, buffers, gapM, rk);
      for (let i = 0; i < rows; i++) jac[i * N + k] = (rk[i] - r0[i]) / EPS;
    }
    const cost = dot(r0);
    for (let m = 0; m < N; m++) {
      let g = 0;
      for (let i = 0; i < rows; i++) g -= jac[i * N + m] * r0[i];
      rhs[m] = g;
      for (let n = 0; n < N; n++) {
        let sum = 0;
        for (let i = 0; i < rows; i++) sum += jac[i * N + m] * jac[i * N + n];
        normal[m * N + n] = sum;
      }
    }
    // A step is taken only where it lowers the cost; each step at most MAX_STEP radians.
    let step: Float64Array = new Float64Array(N);
    while (damping < 1e6) {
      const damped = Float64Array.from(normal);
      for (let m = 0; m < N; m++) damped[m * N + m] += damping;
      step = solve(damped, rhs, N);
      const norm = Math.sqrt(dot(step));
      const scale = Math.min(1, MAX_STEP / Math.max(norm, 1e-12));
      for (let m = 0; m < N; m++) step[m] *= scale;
      const next = Float64Array.from(delta, (d, m) => d + step[m]);
      residuals(rig, c, pose, target, next, trial, buffers, gapM, rk);
      if (dot(rk) < cost) {
        delta = next;
        damping = Math.max(damping / 3, 1e-6);
        break;
      }
      damping *= 4;
    }
    if (Math.sqrt(dot(step)) < 1e-6 || damping >= 1e6) break;
  }
  const { finger, toTarget } = fingerAt(rig, c, pose, delta, target, trial, buffers);
  const cos = finger[0] * toTarget[0] + finger[1] * toTarget[1] + finger[2] * toTarget[2];
  return {
    deltas: delta,
    errorDeg: (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI,
  };
}

/** The chain's joint indices for `arm`, shoulder outwards. */
export function reachJoints(rig: Rig, arm: Arm): number[] {
  return chainOf(rig, arm).joints;
}
