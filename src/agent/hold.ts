/**
 * A point's hold: the steps it keeps pointing for at its hold phase, where the arm is out and
 * still, before it runs the rest of the gesture (the release). While it holds the models pause
 * and the hold is shown by agent/holdPose.ts.
 */
import { shown } from './shown.ts';

/** The longest hold a point takes, seconds. */
export const MAX_HOLD_S = 600;

/**
 * The progress t/N a point holds at: near the median of the shipped agent's apex (its index base
 * out and stillest) over its point styles at their default length (0.36 to 0.40 for the agents
 * trained here; a quick jab's is 0.2, the latest 0.51), past the first quarter, where the hand
 * shape, the head turn and the aim correction are at full weight.
 */
export const HOLD_PHASE = 0.4;

/** Seconds, or until agent.release(). */
export type Hold = number | 'until-release';

/** A point's hold in steps at `fps` (Infinity until release; 0 where none is given). */
export function holdSteps(hold: unknown, fps: number): number {
  if (hold === undefined) return 0;
  if (hold === 'until-release') return Infinity;
  if (typeof hold !== 'number' || !Number.isFinite(hold) || hold < 0 || hold > MAX_HOLD_S)
    throw new Error(
      `point: hold must be seconds from 0 to ${MAX_HOLD_S} or 'until-release', not ${shown(hold)}`,
    );
  return Math.round(hold * fps);
}

/** The step of a point of `frames` steps at which it holds (1..frames - 1). */
export function holdStep(frames: number): number {
  return Math.min(frames - 1, Math.max(1, Math.round(HOLD_PHASE * frames)));
}
