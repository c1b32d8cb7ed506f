/**
 * Joint positions of a PositionSequence for the importer's labels, flags and wave scale: one
 * joint at one frame, the distance between two points, and an arm's length.
 */
import { ELBOW, SHOULDER, SIDE, WRIST } from '../metrics/joints.ts';
import { FRAME_SIZE, type PositionSequence } from '../metrics/sequence.ts';
import type { Arm } from '../rig/objective.ts';

export { ELBOW, INDEX, SHOULDER, SIDE, WRIST } from '../metrics/joints.ts';

/** Joint `joint` (0..9, description-joint order) at frame t, root frame, metres. */
export function at(x: PositionSequence, t: number, joint: number): [number, number, number] {
  const o = t * FRAME_SIZE + joint * 3;
  return [x.data[o], x.data[o + 1], x.data[o + 2]];
}

export const dist = (a: ArrayLike<number>, b: ArrayLike<number>) =>
  Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Shoulder to elbow to wrist at the first frame, metres (1 for an arm of no length). */
export function armLength(x: PositionSequence, arm: Arm): number {
  const s = SIDE[arm];
  return (
    dist(at(x, 0, s + SHOULDER), at(x, 0, s + ELBOW)) +
      dist(at(x, 0, s + ELBOW), at(x, 0, s + WRIST)) || 1
  );
}
