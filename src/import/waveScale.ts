/**
 * A wave's exaggeration on a fixed physical scale, so a file gets the same label whatever else is
 * imported with it. Measured on the waving arm over its raised frames (the wrist at least half
 * its farthest from where it starts), both over the arm's length (shoulder to elbow to wrist at
 * the first frame):
 * - swing: the RMS of the wrist's path (relative to the shoulder) about its SWING_WINDOW moving
 *   average: how far the hand goes to and fro;
 * - height: the median height of the wrist above the shoulder: how high the hand is held.
 * Each is mapped from [lo, hi] to [0, 1] and clamped, and the exaggeration is their mean. The
 * constants were chosen once, on the waves of ../shared/mixamo, to spread them over most of
 * [0, 1]: swing runs from 0.042 (Mixamo's Standing Greeting) to 0.20 (its two-handed Waving),
 * height from -0.35 (Waving Gesture, the hand held low) to 0.86 (Hand Raising); the files that
 * are not flagged get 0.06 to 0.98. Every imported wave's label records the scale
 * (label.exaggerationScale), so a reader can recompute it.
 */
import type { ExaggerationScale } from '../data/clip.ts';
import type { PositionSequence } from '../metrics/index.ts';
import type { Arm } from '../rig/objective.ts';
import { SHOULDER, SIDE, WRIST, armLength } from './jointPositions.ts';

export const WAVE_EXAGGERATION_SCALE: ExaggerationScale = {
  measure: 'wave-swing-height-1',
  swing: { lo: 0.04, hi: 0.2 },
  height: { lo: -0.35, hi: 0.85 },
};
/** The moving average the swing is measured about: 15 frames, half a second. */
export const SWING_WINDOW = 15;
/** Frames whose wrist is this fraction of its farthest from the start count as raised. */
export const RAISED_FRACTION = 0.5;

export interface WaveMeasure {
  /** RMS swing of the wrist over the raised frames, over the arm's length. */
  swing: number;
  /** Median height of the wrist above the shoulder over the raised frames, over the arm's length. */
  height: number;
}

function joint(x: PositionSequence, t: number, j: number, c: number): number {
  return x.data[t * 30 + j * 3 + c];
}

function distance(x: PositionSequence, t: number, i: number, u: number, j: number): number {
  return Math.hypot(
    joint(x, t, i, 0) - joint(x, u, j, 0),
    joint(x, t, i, 1) - joint(x, u, j, 1),
    joint(x, t, i, 2) - joint(x, u, j, 2),
  );
}

export function waveMeasure(x: PositionSequence, arm: Arm): WaveMeasure {
  const s = SIDE[arm];
  const length = armLength(x, arm);
  const reach = Array.from({ length: x.frames }, (_, t) => distance(x, t, s + WRIST, 0, s + WRIST));
  const farthest = Math.max(...reach);
  const raised = reach.map((r) => r >= RAISED_FRACTION * farthest);
  const rel = (t: number, c: number) => joint(x, t, s + WRIST, c) - joint(x, t, s + SHOULDER, c);
  const half = Math.floor(SWING_WINDOW / 2);
  let squares = 0;
  const heights: number[] = [];
  for (let t = 0; t < x.frames; t++) {
    if (!raised[t]) continue;
    const lo = Math.max(0, t - half),
      hi = Math.min(x.frames - 1, t + half);
    for (let c = 0; c < 3; c++) {
      let mean = 0;
      for (let k = lo; k <= hi; k++) mean += rel(k, c);
      squares += (rel(t, c) - mean / (hi - lo + 1)) ** 2;
    }
    heights.push(rel(t, 1) / length);
  }
  heights.sort((a, b) => a - b);
  return {
    swing: Math.sqrt(squares / heights.length) / length,
    height: heights[Math.floor(heights.length / 2)],
  };
}

/** The exaggeration in [0, 1] of a measure on the scale (4 decimals). */
export function waveExaggeration(
  m: WaveMeasure,
  scale: ExaggerationScale = WAVE_EXAGGERATION_SCALE,
): number {
  const unit = ({ lo, hi }: { lo: number; hi: number }, v: number) =>
    Math.min(1, Math.max(0, (v - lo) / (hi - lo)));
  return Math.round(((unit(scale.swing, m.swing) + unit(scale.height, m.height)) / 2) * 1e4) / 1e4;
}
