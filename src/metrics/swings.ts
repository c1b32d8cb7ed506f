/**
 * Wave swings: how often and how far the raised forearm swings side to side, the same definition
 * as wave_swings in training/rlanimate/swings.py.
 */
import { ELBOW, SIDE, WRIST } from './joints.ts';
import { FRAME_SIZE, checkArm, checkMinFrames, type PositionSequence } from './sequence.ts';

/** A swing turns once the tilt has come back this many degrees from its extreme. */
export const SWING_MIN_DEG = 8;
/**
 * Raised: the forearm at least this far up, f_y / |f| (11.5 degrees above horizontal). On the
 * Mixamo wave clips the widest swings tilt the forearm to about 73 degrees from vertical
 * (elevation 0.3), so a threshold of 0.3 or more splits their raised run; below 0.1 the raise
 * itself, the forearm sweeping through horizontal where the tilt runs through 90 degrees, adds
 * false turns.
 */
export const RAISED_ELEVATION = 0.2;

const DEG = 180 / Math.PI;

export interface WaveSwings {
  reversals: number;
  /** Mean peak-to-trough tilt between consecutive turns, degrees; 0 below two turns. */
  amplitudeDeg: number;
  /** Length of the longest run of raised frames, where the swings are counted. */
  raisedFrames: number;
}

/**
 * The extremes a 1-D path turns at, with hysteresis: a turn counts once the path has come back at
 * least `stroke` from its extreme (the first departure only sets the direction). Returns each
 * turn's extreme value, in order.
 */
export function turningPoints(path: ArrayLike<number>, stroke: number): number[] {
  const turns: number[] = [];
  let direction = 0,
    hi = -Infinity,
    lo = Infinity;
  for (let t = 0; t < path.length; t++) {
    const s = path[t];
    hi = Math.max(hi, s);
    lo = Math.min(lo, s);
    if (direction >= 0 && s <= hi - stroke) {
      if (direction > 0) turns.push(hi);
      direction = -1;
      hi = lo = s;
    } else if (direction <= 0 && s >= lo + stroke) {
      if (direction < 0) turns.push(lo);
      direction = 1;
      hi = lo = s;
    }
  }
  return turns;
}

/**
 * Count and size of the raised forearm's side-to-side swings.
 *
 * f_t = wrist - elbow of the arm. A frame is raised when f_y / |f| >= RAISED_ELEVATION; over the
 * longest run of raised frames (the first of equal runs), theta_t = atan2(f_x, f_y) in degrees
 * (the forearm's tilt in the frontal plane; f_y > 0 there, so theta stays within +-90 and never
 * wraps). reversals counts theta's turns with hysteresis SWING_MIN_DEG (turningPoints);
 * amplitudeDeg is the mean of |theta at a turn - theta at the next turn|. A wave swings at least
 * twice side to side when reversals >= 4.
 */
export function waveSwings(x: PositionSequence, arm: 'left' | 'right'): WaveSwings {
  checkArm(arm);
  checkMinFrames(x, 'positions', 1);
  const e = (SIDE[arm] + ELBOW) * 3,
    w = (SIDE[arm] + WRIST) * 3;
  const raised = (t: number) => {
    const o = t * FRAME_SIZE;
    const fx = x.data[o + w] - x.data[o + e],
      fy = x.data[o + w + 1] - x.data[o + e + 1],
      fz = x.data[o + w + 2] - x.data[o + e + 2];
    const length = Math.sqrt(fx * fx + fy * fy + fz * fz);
    return fy >= RAISED_ELEVATION * length && length > 0;
  };
  let start = 0,
    end = 0;
  for (let t = 0, run = -1; t <= x.frames; t++) {
    const on = t < x.frames && raised(t);
    if (on && run < 0) run = t;
    else if (!on && run >= 0) {
      if (t - run > end - start) [start, end] = [run, t];
      run = -1;
    }
  }
  const theta = new Float64Array(end - start);
  for (let t = start; t < end; t++) {
    const o = t * FRAME_SIZE;
    theta[t - start] =
      Math.atan2(x.data[o + w] - x.data[o + e], x.data[o + w + 1] - x.data[o + e + 1]) * DEG;
  }
  const turns = turningPoints(theta, SWING_MIN_DEG);
  let sum = 0;
  for (let k = 1; k < turns.length; k++) sum += Math.abs(turns[k] - turns[k - 1]);
  return {
    reversals: turns.length,
    amplitudeDeg: turns.length >= 2 ? sum / (turns.length - 1) : 0,
    raisedFrames: end - start,
  };
}
