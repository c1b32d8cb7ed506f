/**
 * Turning in place before a point: the models point well only at targets within about 60
 * degrees of ahead, so a point at a target further round first turns the character to face it,
 * as a person turns before pointing: the stepping of a real standing turn (agent/turnMotion.ts,
 * from public/models/turns.json), the upper body leading and the arm rising over its last part.
 *
 * Headings are radians about +Y from the embedder's root frame (heading 0): at heading h the
 * character's ahead, +Z of its own root frame, is (sin h, 0, cos h) there, as three.js turns an
 * object by h about Y.
 */

/** Targets further than this from ahead (azimuth, degrees) are turned to first, where a point may turn. */
export const TURN_THRESHOLD_DEG = 60;
/**
 * Targets nearer the vertical axis through the hips than this (metres) give no direction to turn
 * to: they are pointed at from where the character faces (the floor at its feet, say).
 */
export const BODY_RADIUS_M = 0.25;

const THRESHOLD = (TURN_THRESHOLD_DEG * Math.PI) / 180;

/** `target` (the embedder's root frame) in the root frame of a character at `heading`. */
export function toHeadingFrame(target: ArrayLike<number>, heading: number): number[] {
  const c = Math.cos(heading),
    s = Math.sin(heading);
  return [target[0] * c - target[2] * s, target[1], target[0] * s + target[2] * c];
}

/**
 * Points [x, y, z, ...] in the root frame of a character at `heading`, in the embedder's root
 * frame: the inverse of toHeadingFrame, for a whole pose's joint positions.
 */
export function fromHeadingFrame(points: ArrayLike<number>, heading: number): Float64Array {
  const c = Math.cos(heading),
    s = Math.sin(heading);
  const out = new Float64Array(points.length);
  for (let j = 0; j < points.length; j += 3) {
    out[j] = points[j] * c + points[j + 2] * s;
    out[j + 1] = points[j + 1];
    out[j + 2] = -points[j] * s + points[j + 2] * c;
  }
  return out;
}

/** The turn (radians, (-pi, pi], positive toward +X) that makes the root face `target` (its own frame). */
export function azimuth(target: ArrayLike<number>): number {
  return Math.atan2(target[0], target[2]);
}

/**
 * The turn a point at `target` (the root frame at the current heading) needs: 0 where the target
 * is within TURN_THRESHOLD_DEG of ahead or within BODY_RADIUS_M of the vertical axis through the
 * hips (above the head or at the feet: pointed at as it is; one on the torso or the head is
 * refused by the point itself, rig/bodyTarget.ts).
 */
export function turnFor(target: ArrayLike<number>): number {
  if (Math.hypot(target[0], target[2]) < BODY_RADIUS_M) return 0;
  const a = azimuth(target);
  return Math.abs(a) > THRESHOLD ? a : 0;
}

/** The mod-2pi difference a - b in (-pi, pi]. */
export function angleDiff(a: number, b: number): number {
  const d = (a - b) % (2 * Math.PI);
  return d > Math.PI ? d - 2 * Math.PI : d <= -Math.PI ? d + 2 * Math.PI : d;
}
