/**
 * The paper's metrics (docs/contract.md, "Metrics"), the same definitions as
 * training/rlanimate/metrics.py: score (eq. 8, 9), smoothness, jitter, wrist jerk; and beside them
 * for real motion (the same section): the score without its penalty, the mean joint error, the
 * largest joint step and the pointing error on the visible finger (wave swings and torso
 * penetration are in swings.ts and penetration.ts).
 */
import { INDEX, SIDE, TIP_SIDE, WRIST } from './joints.ts';
import { createSavgol, savgolFilter } from './savgol.ts';
import {
  FRAME_SIZE,
  MetricInputError,
  SEQUENCE_JOINTS,
  TIP_FRAME_SIZE,
  checkArm,
  checkMinFrames,
  checkSameLength,
  checkTips,
  type PositionSequence,
  type TipSequence,
} from './sequence.ts';

export const SG_WINDOW = 11;
export const SG_ORDER = 3;
export const PENALTY_BASE = 1.01;
export const FPS = 30;
const DEG = 180 / Math.PI;

const filter = createSavgol(SG_WINDOW, SG_ORDER);

/** error_t: the sum over joints of the L1 distance (eq. 8). */
export function frameErrors(gen: PositionSequence, ref: PositionSequence): Float64Array {
  checkSameLength(gen, ref);
  checkMinFrames(gen, 'gen', 1);
  const e = new Float64Array(gen.frames);
  for (let t = 0; t < gen.frames; t++) {
    let s = 0;
    for (let k = 0; k < FRAME_SIZE; k++)
      s += Math.abs(gen.data[t * FRAME_SIZE + k] - ref.data[t * FRAME_SIZE + k]);
    e[t] = s;
  }
  return e;
}

/** 100 - total / frames with total = sum error_t + sum max(0, log_1.01 error_t) (eq. 9). */
export function score(gen: PositionSequence, ref: PositionSequence): number {
  const e = frameErrors(gen, ref);
  let total = 0;
  for (const err of e) total += err + (err > 1 ? Math.log(err) / Math.log(PENALTY_BASE) : 0);
  return 100 - total / e.length;
}

/** R(x): the L1 residual of x against its Savitzky-Golay smoothing. */
export function residual(x: PositionSequence): number {
  checkMinFrames(x, 'positions', SG_WINDOW);
  const smooth = savgolFilter(filter, x.data, x.frames, FRAME_SIZE);
  let s = 0;
  for (let i = 0; i < x.data.length; i++) s += Math.abs(x.data[i] - smooth[i]);
  return s;
}

/** 100 (1 - max(0, R(gen) - R(ref)) / M(ref)), floored at 0; M(ref) the L1 norm of ref. */
export function smoothness(gen: PositionSequence, ref: PositionSequence): number {
  checkSameLength(gen, ref);
  checkMinFrames(gen, 'gen', SG_WINDOW);
  let magnitude = 0;
  for (const v of ref.data) magnitude += Math.abs(v);
  if (magnitude <= 0)
    throw new MetricInputError('ref: every position is at the origin, smoothness is undefined');
  return Math.max(0, 100 * (1 - Math.max(0, residual(gen) - residual(ref)) / magnitude));
}

/** Without a reference: R(x) per frame and joint, in millimetres. */
export function jitterMm(x: PositionSequence): number {
  return (1000 * residual(x)) / (x.frames * SEQUENCE_JOINTS);
}

/** Mean magnitude of the wrists' third derivative (m/s^3), by third differences. */
export function wristJerk(x: PositionSequence, fps = FPS): number {
  checkMinFrames(x, 'positions', 4);
  let sum = 0;
  let count = 0;
  for (const side of [SIDE.left, SIDE.right]) {
    const j = (side + WRIST) * 3;
    for (let t = 0; t + 3 < x.frames; t++) {
      let sq = 0;
      for (let c = 0; c < 3; c++) {
        const at = (k: number) => x.data[(t + k) * FRAME_SIZE + j + c];
        const d3 = (at(3) - 3 * at(2) + 3 * at(1) - at(0)) * fps ** 3;
        sq += d3 * d3;
      }
      sum += Math.sqrt(sq);
      count++;
    }
  }
  return sum / count;
}

export const APEX_BAND = 0.6; // extended: the index base at least this fraction of its farthest from its start
export const APEX_STILL_M = 0.0015; // still: within this many metres per frame of the stillest extended frame
export const APEX_SMOOTH = 2; // the speed's moving average reaches this many frames either side

function longestRunMiddle(flags: ArrayLike<boolean>): number {
  let best = 0,
    bestLength = 0,
    start = -1;
  for (let t = 0; t <= flags.length; t++) {
    const on = t < flags.length && flags[t];
    if (on && start < 0) start = t;
    else if (!on && start >= 0) {
      if (t - start > bestLength) [best, bestLength] = [Math.floor((start + t - 1) / 2), t - start];
      start = -1;
    }
  }
  return best;
}

/**
 * The index base's speed in metres per frame: central differences (one-sided at the ends), then
 * a moving average over 2 * APEX_SMOOTH + 1 frames (the ends repeated), as metrics.py.
 */
export function indexSpeed(x: PositionSequence, arm: 'left' | 'right'): Float64Array {
  const i = (SIDE[arm] + INDEX) * 3;
  const n = x.frames;
  const out = new Float64Array(n);
  if (n < 2) return out;
  const gap = (a: number, b: number) =>
    Math.hypot(
      x.data[a * FRAME_SIZE + i] - x.data[b * FRAME_SIZE + i],
      x.data[a * FRAME_SIZE + i + 1] - x.data[b * FRAME_SIZE + i + 1],
      x.data[a * FRAME_SIZE + i + 2] - x.data[b * FRAME_SIZE + i + 2],
    );
  const v = new Float64Array(n);
  for (let t = 1; t < n - 1; t++) v[t] = gap(t + 1, t - 1) / 2;
  v[0] = gap(1, 0);
  v[n - 1] = gap(n - 1, n - 2);
  const width = 2 * APEX_SMOOTH + 1;
  for (let t = 0; t < n; t++) {
    let sum = 0;
    for (let k = t - APEX_SMOOTH; k <= t + APEX_SMOOTH; k++)
      sum += v[Math.min(n - 1, Math.max(0, k))];
    out[t] = sum / width;
  }
  return out;
}

/**
 * The frame of greatest arm extension, taken as the hold of the point: the middle of the longest
 * run of extended frames that are (nearly) as still as the stillest extended frame (as
 * metrics.py: a relaxed arm hangs as straight as a pointing one, and pointing low the elbow's
 * fold carries the hand farther in transit, while it still sweeps, than at the hold).
 */
export function apexFrame(x: PositionSequence, arm: 'left' | 'right'): number {
  const i = (SIDE[arm] + INDEX) * 3;
  const reach = new Float64Array(x.frames);
  for (let t = 0; t < x.frames; t++) {
    const o = t * FRAME_SIZE + i;
    reach[t] = Math.hypot(
      x.data[o] - x.data[i],
      x.data[o + 1] - x.data[i + 1],
      x.data[o + 2] - x.data[i + 2],
    );
  }
  const band = APEX_BAND * Math.max(...reach);
  const speed = indexSpeed(x, arm);
  let stillest = Infinity;
  for (let t = 0; t < x.frames; t++) if (reach[t] >= band) stillest = Math.min(stillest, speed[t]);
  const still = Array.from(
    { length: x.frames },
    (_, t) => reach[t] >= band && speed[t] <= stillest + APEX_STILL_M,
  );
  return longestRunMiddle(still);
}

/** 100 - sum error_t / frames: the score without eq. 9's log penalty. */
export function scoreWithoutPenalty(gen: PositionSequence, ref: PositionSequence): number {
  const e = frameErrors(gen, ref);
  let total = 0;
  for (const err of e) total += err;
  return 100 - total / e.length;
}

/** 100 * mean over frames and the 10 joints of |gen_tj - ref_tj| (Euclidean), centimetres. */
export function meanJointErrorCm(gen: PositionSequence, ref: PositionSequence): number {
  checkSameLength(gen, ref);
  checkMinFrames(gen, 'gen', 1);
  let sum = 0;
  for (let k = 0; k < gen.data.length; k += 3) {
    const dx = gen.data[k] - ref.data[k],
      dy = gen.data[k + 1] - ref.data[k + 1],
      dz = gen.data[k + 2] - ref.data[k + 2];
    sum += Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
  return (100 * sum) / (gen.frames * SEQUENCE_JOINTS);
}

/** The largest per-frame move of one joint: its size, the frame it arrives at, the joint. */
export interface JointStep {
  stepM: number;
  /** 1..frames-1: the joint moves from frame - 1 to frame */
  frame: number;
  /** 0..9 in description-joint order */
  joint: number;
}

/**
 * max over t >= 1 and joints j of |x_tj - x_(t-1)j| (Euclidean, metres): a "pop". The first
 * (frame, then joint) of equal largest moves is the one named.
 */
export function maxJointStep(x: PositionSequence): JointStep {
  checkMinFrames(x, 'positions', 2);
  const best: JointStep = { stepM: -1, frame: 1, joint: 0 };
  for (let t = 1; t < x.frames; t++) {
    for (let j = 0; j < SEQUENCE_JOINTS; j++) {
      const o = t * FRAME_SIZE + j * 3,
        p = o - FRAME_SIZE;
      const dx = x.data[o] - x.data[p],
        dy = x.data[o + 1] - x.data[p + 1],
        dz = x.data[o + 2] - x.data[p + 2];
      const step = Math.sqrt(dx * dx + dy * dy + dz * dz);
      if (step > best.stepM) {
        best.stepM = step;
        best.frame = t;
        best.joint = j;
      }
    }
  }
  return best;
}

/** The largest per-frame move of any of the 10 joints, metres (maxJointStep says where). */
export function maxJointStepM(x: PositionSequence): number {
  return maxJointStep(x).stepM;
}

/**
 * The pointing error on the visible index finger: at the apex frame t of x (apexFrame), the angle
 * (degrees) between tip_t - base_t and target - base_t, base the arm's index base (HandIndex1)
 * and tip its fingertip (HandIndex4) from tips.
 */
export function fingerErrorDeg(
  x: PositionSequence,
  tips: TipSequence,
  target: ArrayLike<number>,
  arm: 'left' | 'right',
): number {
  checkArm(arm);
  checkMinFrames(x, 'positions', 1);
  checkTips(tips, x.frames);
  if (target.length !== 3 || !Array.from(target).every(Number.isFinite)) {
    throw new MetricInputError('target must be three finite numbers');
  }
  const t = apexFrame(x, arm);
  const b = t * FRAME_SIZE + (SIDE[arm] + INDEX) * 3,
    k = t * TIP_FRAME_SIZE + TIP_SIDE[arm] * 3;
  const fx = tips.data[k] - x.data[b],
    fy = tips.data[k + 1] - x.data[b + 1],
    fz = tips.data[k + 2] - x.data[b + 2];
  const tx = target[0] - x.data[b],
    ty = target[1] - x.data[b + 1],
    tz = target[2] - x.data[b + 2];
  const nf = Math.sqrt(fx * fx + fy * fy + fz * fz),
    nt = Math.sqrt(tx * tx + ty * ty + tz * tz);
  if (nf < 1e-9)
    throw new MetricInputError(`tips: the ${arm} fingertip is at the index base at frame ${t}`);
  if (nt < 1e-9)
    throw new MetricInputError('target is at the index finger: no direction to compare');
  const cos = (fx * tx + fy * ty + fz * tz) / (nf * nt);
  return Math.acos(Math.min(1, Math.max(-1, cos))) * DEG;
}
