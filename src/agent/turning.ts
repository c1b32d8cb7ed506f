/**
 * Turning in place before a point: the models point well only at targets within about 60
 * degrees of ahead, so a point at a target further round first yaws the whole character (feet
 * planted, about the vertical axis through the hips) until it faces the target, as a person
 * turns before pointing. The turn is eased in and out and never faster than TURN_RATE_DEG_S; it
 * runs on the pool's fixed steps, so it lasts the same whatever the display's rate.
 *
 * Headings are radians about +Y from the embedder's root frame (heading 0): at heading h the
 * character's ahead, +Z of its own root frame, is (sin h, 0, cos h) there, as three.js turns an
 * object by h about Y.
 */
import { fkRig } from '../rig/fk.ts';
import type { Rig } from '../rig/rig.ts';

/** Targets further than this from ahead (azimuth, degrees) are turned to first, where a point may turn. */
export const TURN_THRESHOLD_DEG = 60;
/** The fastest a turn goes, degrees a second: a person's brisk turn on the spot. */
export const TURN_RATE_DEG_S = 120;
/** Seconds a turn takes to reach its rate and to come to rest again. */
export const TURN_EASE_S = 0.25;
/** Targets nearer the vertical axis through the hips than this (metres) give no direction to turn to. */
export const BODY_RADIUS_M = 0.25;

const RATE = (TURN_RATE_DEG_S * Math.PI) / 180;
const THRESHOLD = (TURN_THRESHOLD_DEG * Math.PI) / 180;

/** `target` (the embedder's root frame) in the root frame of a character at `heading`. */
export function toHeadingFrame(target: ArrayLike<number>, heading: number): number[] {
  const c = Math.cos(heading),
    s = Math.sin(heading);
  return [target[0] * c - target[2] * s, target[1], target[0] * s + target[2] * c];
}

/** The turn (radians, (-pi, pi], positive toward +X) that makes the root face `target` (its own frame). */
export function azimuth(target: ArrayLike<number>): number {
  return Math.atan2(target[0], target[2]);
}

/**
 * The turn a point at `target` (the root frame at the current heading) needs: 0 where the target
 * is within TURN_THRESHOLD_DEG of ahead or right above or below the hips (where the models point
 * as they are); throws where the target is on the character's own body.
 */
export function turnFor(rig: Rig, target: ArrayLike<number>): number {
  const horizontal = Math.hypot(target[0], target[2]);
  if (horizontal < BODY_RADIUS_M) {
    if (target[1] <= bodyTop(rig))
      throw new Error(
        `point: the target is on the character's own body (within ${BODY_RADIUS_M} m of its ` +
          'vertical axis); there is no direction to turn and point in',
      );
    return 0;
  }
  const a = azimuth(target);
  return Math.abs(a) > THRESHOLD ? a : 0;
}

const tops = new WeakMap<Rig, number>();

/** The height of the head's top above the hips at rest, with a hand's breadth of margin. */
function bodyTop(rig: Rig): number {
  let top = tops.get(rig);
  if (top === undefined) {
    const p = fkRig(rig, rig.neutral).positions;
    top = -Infinity;
    for (let k = 1; k < p.length; k += 3) top = Math.max(top, p[k]);
    top += 0.1;
    tops.set(rig, top);
  }
  return top;
}

/**
 * A turn from one heading to another: a cosine ease up to the rate, a cruise at it, and the ease
 * back down (short turns ease up and down with the same acceleration and never reach the rate).
 * `at(step)` is the heading after that many of its steps; it reaches `to` at `frames`.
 */
export class Turn {
  readonly frames: number;
  private readonly distance: number;
  private readonly sign: number;
  private readonly peak: number;
  private readonly ease: number;
  private readonly seconds: number;

  constructor(
    readonly from: number,
    readonly to: number,
    private readonly fps: number,
  ) {
    const d = to - from;
    this.distance = Math.abs(d);
    this.sign = Math.sign(d);
    if (this.distance >= RATE * TURN_EASE_S) {
      this.ease = TURN_EASE_S;
      this.peak = RATE;
    } else {
      this.ease = Math.sqrt((this.distance * TURN_EASE_S) / RATE);
      this.peak = this.ease > 0 ? this.distance / this.ease : 0;
    }
    this.seconds = this.peak > 0 ? this.distance / this.peak + this.ease : 0;
    this.frames = Math.ceil(this.seconds * fps - 1e-9);
  }

  at(step: number): number {
    if (step >= this.frames) return this.to;
    return this.from + this.sign * this.covered(Math.max(0, step / this.fps));
  }

  /** Radians covered `s` seconds in; symmetric about the turn's middle. */
  private covered(s: number): number {
    const { peak: p, ease: q, seconds: t } = this;
    if (s > t - q) return this.distance - this.covered(t - s);
    if (s < q) return p * (s / 2 - (q / (2 * Math.PI)) * Math.sin((Math.PI * s) / q));
    return (p * q) / 2 + p * (s - q);
  }
}

/** The mod-2pi difference a - b in (-pi, pi]. */
export function angleDiff(a: number, b: number): number {
  const d = (a - b) % (2 * Math.PI);
  return d > Math.PI ? d - 2 * Math.PI : d <= -Math.PI ? d + 2 * Math.PI : d;
}
