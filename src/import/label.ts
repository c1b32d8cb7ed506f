/**
 * Auto-labelling of imported motion, on the 10 metric joints (shoulder, arm, forearm, hand,
 * index base per side) in the root frame, so labels and metrics see the same positions:
 * - the arm is the side whose wrist travels further;
 * - leading and trailing rest (both hands within REST_M of the first or last frame) is trimmed;
 * - the motion's own type: a wave swings the raised forearm to and fro. The index base's path
 *   about the elbow is followed on each axis and its turns of STROKE_M or more counted (the
 *   metrics' turningPoints); with WAVE_REVERSALS or more on one axis (two swings out and back)
 *   while the forearm points at least WAVE_FOREARM_ELEVATION upwards (its 75th percentile), the
 *   motion is waving. A reach out and back turns once or twice; an angry, jabbing point turns
 *   often with a level forearm;
 * - the pointing target is on the ray of the finger people see, the index finger from its base
 *   (HandIndex1) to its tip (HandIndex4), at the apex frame of the metrics (apexFrame),
 *   TARGET_DISTANCE_M beyond the tip (a clip shows a direction, not a distance), so the
 *   metrics' fingerErrorDeg of a clip against its own label is zero;
 * - the wave measure (waveScale.ts) on the labelled arm, which maps to the exaggeration on a
 *   fixed scale.
 */
import { apexFrame, turningPoints, type PositionSequence } from '../metrics/index.ts';
import type { Arm } from '../rig/objective.ts';
import { ELBOW, INDEX, SHOULDER, SIDE, WRIST, at, dist } from './jointPositions.ts';
import { waveMeasure, type WaveMeasure } from './waveScale.ts';

export const REST_M = 0.015;
export const REST_MARGIN_FRAMES = 3;
export const STROKE_M = 0.05;
// On ../shared/mixamo, points that turn often keep the forearm level or lower (<= 0.01) and
// waves raise it (>= 0.23); 0.15 (9 degrees up) lies between.
export const WAVE_FOREARM_ELEVATION = 0.15;
export const WAVE_REVERSALS = 4;
export const SMOOTHING_FRAMES = 15;
export const TARGET_DISTANCE_M = 1.5;

/** The frames [start, end] (inclusive) left after trimming rest at both ends, or null if still. */
export function activeRange(x: PositionSequence): [number, number] | null {
  const hands = [SIDE.left + WRIST, SIDE.right + WRIST];
  const moved = (t: number, ref: number) =>
    hands.some((j) => dist(at(x, t, j), at(x, ref, j)) > REST_M);
  let first = -1,
    last = -1;
  for (let t = 0; t < x.frames; t++)
    if (moved(t, 0)) {
      first = t;
      break;
    }
  for (let t = x.frames - 1; t >= 0; t--)
    if (moved(t, x.frames - 1)) {
      last = t;
      break;
    }
  if (first < 0 || last < 0) return null;
  return [
    Math.max(0, first - REST_MARGIN_FRAMES),
    Math.min(x.frames - 1, last + REST_MARGIN_FRAMES),
  ];
}

export function wristTravel(x: PositionSequence, arm: Arm): number {
  let s = 0;
  for (let t = 1; t < x.frames; t++)
    s += dist(at(x, t, SIDE[arm] + WRIST), at(x, t - 1, SIDE[arm] + WRIST));
  return s;
}

export interface Oscillation {
  /** Turns of the index base about the elbow of STROKE_M or more, on its busiest axis. */
  reversals: number;
  /** RMS of the hand's deviation from its 0.5 s moving average, metres. */
  amplitudeM: number;
  /** 75th percentile of the forearm's elevation (the vertical part of elbow to wrist). */
  forearmElevation: number;
}

const percentile = (xs: number[], q: number) => {
  const sorted = [...xs].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
};

export function oscillation(x: PositionSequence, arm: Arm): Oscillation {
  const s = SIDE[arm];
  const turns = [0, 1, 2].map(
    (c) =>
      turningPoints(
        Array.from({ length: x.frames }, (_, t) => at(x, t, s + INDEX)[c] - at(x, t, s + ELBOW)[c]),
        STROKE_M,
      ).length,
  );
  const elevation = Array.from({ length: x.frames }, (_, t) => {
    const e = at(x, t, s + ELBOW),
      w = at(x, t, s + WRIST);
    return (w[1] - e[1]) / (dist(e, w) || 1);
  });
  const rel = Array.from({ length: x.frames }, (_, t) => {
    const h = at(x, t, s + WRIST),
      sh = at(x, t, s + SHOULDER);
    return [h[0] - sh[0], h[1] - sh[1], h[2] - sh[2]];
  });
  const half = Math.floor(SMOOTHING_FRAMES / 2);
  let sq = 0;
  rel.forEach((p, t) => {
    const lo = Math.max(0, t - half),
      hi = Math.min(x.frames - 1, t + half);
    for (let c = 0; c < 3; c++) {
      let mean = 0;
      for (let k = lo; k <= hi; k++) mean += rel[k][c] / (hi - lo + 1);
      sq += (p[c] - mean) ** 2;
    }
  });
  return {
    reversals: Math.max(...turns),
    amplitudeM: Math.sqrt(sq / x.frames),
    forearmElevation: percentile(elevation, 0.75),
  };
}

/** Per frame, the left then the right index fingertip (HandIndex4), root frame: [frames][2][3]. */
export type Fingertips = ArrayLike<ArrayLike<ArrayLike<number>>>;

export interface MotionLabel {
  arm: Arm;
  travelM: { left: number; right: number };
  motionType: 'point' | 'wave';
  oscillation: Oscillation;
  waveMeasure: WaveMeasure;
  apexFrame: number;
  target: [number, number, number];
}

/** The visible finger at frame t: its base (HandIndex1) and its unit direction to the tip. */
function fingerRay(
  x: PositionSequence,
  tips: Fingertips,
  t: number,
  arm: Arm,
): { tip: number[]; direction: number[] } {
  const base = at(x, t, SIDE[arm] + INDEX);
  const tip = Array.from(tips[t][arm === 'left' ? 0 : 1]);
  const ray = [tip[0] - base[0], tip[1] - base[1], tip[2] - base[2]];
  const n = Math.hypot(...ray) || 1;
  return { tip, direction: ray.map((v) => v / n) };
}

/** Labels a motion from its 10 metric joints and its fingertips (both root frame, per frame). */
export function labelMotion(x: PositionSequence, tips: Fingertips): MotionLabel {
  if (tips.length !== x.frames)
    throw new Error(`${tips.length} frames of fingertips for ${x.frames} frames of motion`);
  const travelM = { left: wristTravel(x, 'left'), right: wristTravel(x, 'right') };
  const arm: Arm = travelM.left >= travelM.right ? 'left' : 'right';
  const osc = oscillation(x, arm);
  const apex = apexFrame(x, arm);
  const { tip, direction } = fingerRay(x, tips, apex, arm);
  const round = (v: number) => Math.round(v * 1e6) / 1e6;
  return {
    arm,
    travelM,
    motionType:
      osc.reversals >= WAVE_REVERSALS && osc.forearmElevation >= WAVE_FOREARM_ELEVATION
        ? 'wave'
        : 'point',
    oscillation: osc,
    waveMeasure: waveMeasure(x, arm),
    apexFrame: apex,
    target: [0, 1, 2].map((c) => round(tip[c] + direction[c] * TARGET_DISTANCE_M)) as [
      number,
      number,
      number,
    ],
  };
}
