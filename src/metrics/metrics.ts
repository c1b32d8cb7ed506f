/**
 * The paper's metrics (DESIGN.md section 6), the same definitions as
 * training/rlanimate/metrics.py: score (eq. 8, 9), smoothness, jitter, pointing error, wrist jerk.
 */
import { createSavgol, savgolFilter } from './savgol.ts';
import {
  FRAME_SIZE,
  MetricInputError,
  SEQUENCE_JOINTS,
  checkMinFrames,
  checkSameLength,
  type PositionSequence,
} from './sequence.ts';

export const SG_WINDOW = 11;
export const SG_ORDER = 3;
export const PENALTY_BASE = 1.01;
export const FPS = 30;
const SIDE = { left: 0, right: 5 } as const;
const WRIST = 3,
  INDEX = 4;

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

/**
 * Angle (degrees) between the hand's pointing direction (wrist to index base) and the direction
 * from the index base to the target, at the apex frame.
 */
export function pointingErrorDeg(
  x: PositionSequence,
  target: ArrayLike<number>,
  arm: 'left' | 'right',
): number {
  if (arm !== 'left' && arm !== 'right')
    throw new MetricInputError(`arm must be 'left' or 'right', not ${String(arm)}`);
  if (target.length !== 3 || !Array.from(target).every(Number.isFinite)) {
    throw new MetricInputError('target must be three finite numbers');
  }
  checkMinFrames(x, 'positions', 1);
  const t = apexFrame(x, arm);
  const s = SIDE[arm];
  const w = t * FRAME_SIZE + (s + WRIST) * 3,
    i = t * FRAME_SIZE + (s + INDEX) * 3;
  const hand = [0, 1, 2].map((c) => x.data[i + c] - x.data[w + c]);
  const toTarget = [0, 1, 2].map((c) => target[c] - x.data[i + c]);
  const nh = Math.hypot(...hand),
    nt = Math.hypot(...toTarget);
  if (nh < 1e-9 || nt < 1e-9)
    throw new MetricInputError('target is at the index finger: no direction to compare');
  const cos = (hand[0] * toTarget[0] + hand[1] * toTarget[1] + hand[2] * toTarget[2]) / (nh * nt);
  return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
}
