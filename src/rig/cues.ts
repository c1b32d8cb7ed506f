/**
 * The two cues of a gesture's condition (docs/contract.md, "Condition"), the same definitions as
 * training/rlanimate/objective.py: how near a pointing target is, which the objective's unit
 * vector drops, and how fast the gesture runs, which t/N tells only from its second step.
 */
import { pointDirection, shoulderRestPosition, type Arm, type Gesture } from './objective.ts';
import type { Rig } from './rig.ts';

export const CUE_SIZE = 2;
/** nearness = NEAR_M / the target's distance from the pointing shoulder's rest position. */
export const NEAR_M = 0.5;
/** Targets nearer than NEAR_M / MAX_NEARNESS (0.25 m) read as that near. */
export const MAX_NEARNESS = 2;
/** tempo = ln(N / TEMPO_FRAMES). */
export const TEMPO_FRAMES = 90;

/** min(MAX_NEARNESS, NEAR_M / d), d the target's distance from the arm's shoulder at rest. */
export function nearness(rig: Rig, target: ArrayLike<number>, arm: Arm): number {
  const s = shoulderRestPosition(rig, arm);
  if (target.length !== 3 || !Array.from(target).every(Number.isFinite))
    throw new Error(
      `target must be three finite numbers, not ${JSON.stringify(Array.from(target))}`,
    );
  const d = Math.hypot(target[0] - s[0], target[1] - s[1], target[2] - s[2]);
  return Math.min(MAX_NEARNESS, NEAR_M / Math.max(d, 1e-9));
}

/** ln(N / TEMPO_FRAMES) for a gesture of N frames. */
export function tempo(frames: number): number {
  if (!Number.isInteger(frames) || frames < 1)
    throw new Error(`frames must be a positive integer, not ${frames}`);
  return Math.log(frames / TEMPO_FRAMES);
}

/** [nearness, tempo] of a gesture of N frames (a wave's nearness is 0), written to `out`. */
export function gestureCues(
  rig: Rig,
  gesture: Gesture,
  frames: number,
  out: Float64Array | Float32Array = new Float64Array(CUE_SIZE),
): Float64Array | Float32Array {
  if (gesture.type === 'point') {
    pointDirection(rig, gesture.target, gesture.arm); // the objective's checks
    out[0] = nearness(rig, gesture.target, gesture.arm);
  } else if (gesture.type === 'wave') {
    out[0] = 0;
  } else {
    throw new Error(`unknown gesture type ${JSON.stringify((gesture as { type: unknown }).type)}`);
  }
  out[1] = tempo(frames);
  return out;
}
