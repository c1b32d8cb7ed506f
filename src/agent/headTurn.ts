/**
 * Head turn, a presentation layer like the gaze: the models keep the head near ahead while they
 * point, where a person looks at what they point at. The neck and head turn toward the pointing
 * target (the neck NECK_SHARE of the turn, the head the rest), so that the head faces it up to
 * HEAD_YAW_LIMIT_DEG either side of the character's ahead and HEAD_PITCH_LIMIT_DEG up or down,
 * a person's comfortable range; the eyes (the gaze layer, after this one) take what is left.
 * Weighted like the hand shape by the gesture's progress: in over a point's first quarter, full
 * through its hold, back to the models' own head by its end. Allocates nothing.
 */
import type { PoseBuffers } from '../rig/fk.ts';
import { hypot2, hypot3 } from '../rig/hypot.ts';
import { fromAngleAxis, inv, mul, mulVec, type Vec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';

export const HEAD_YAW_LIMIT_DEG = 70;
export const HEAD_PITCH_LIMIT_DEG = 40;
/** The neck's part of the turn; the head turns the rest on it. */
const NECK_SHARE = 0.4;

const YAW = (HEAD_YAW_LIMIT_DEG * Math.PI) / 180;
const PITCH = (HEAD_PITCH_LIMIT_DEG * Math.PI) / 180;
const AHEAD = Float64Array.of(0, 0, 1);

/** Where the head faces in a pose's FK: the head bone's +Z (the face at rest), as yaw and pitch (radians, root frame). */
export function headFacing(rig: Rig, fk: PoseBuffers): { yaw: number; pitch: number } {
  const f = new Float64Array(3);
  mulVec(f, 0, fk.rotations, rig.index('Head') * 4, AHEAD, 0);
  return { yaw: Math.atan2(f[0], f[2]), pitch: Math.asin(Math.min(1, Math.max(-1, f[1]))) };
}

export class HeadTurn {
  private readonly neck: number;
  private readonly head: number;
  /** The joints the look is taken from (the eyes, or the head where the rig has none). */
  private readonly eyes: number[];
  private readonly f = new Float64Array(3);
  private readonly axis = new Float64Array(3);
  private readonly local = new Float64Array(3);
  private readonly q = new Float64Array(4);
  private readonly turn = new Float64Array(4);

  constructor(rig: Rig) {
    this.neck = rig.index('Neck');
    this.head = rig.index('Head');
    const eyes = Array.from(rig.effectorJoints).filter((j) => /Eye$/.test(rig.joints[j]));
    this.eyes = eyes.length > 0 ? eyes : [this.head];
  }

  /**
   * Turns the neck and head of `pose` (in place) toward `target` (root frame) by `weight` in
   * [0, 1]; `fk` holds the FK of `pose` and is left as it was (stale for the head's subtree).
   */
  apply(pose: Vec, fk: PoseBuffers, target: ArrayLike<number>, weight: number): void {
    if (weight <= 0) return;
    const p = fk.positions;
    let dx = target[0],
      dy = target[1],
      dz = target[2];
    for (let e = 0; e < this.eyes.length; e++) {
      const j = this.eyes[e];
      dx -= p[j * 3] / this.eyes.length;
      dy -= p[j * 3 + 1] / this.eyes.length;
      dz -= p[j * 3 + 2] / this.eyes.length;
    }
    // The direction to face: the target's, within the limits.
    const yaw = Math.min(YAW, Math.max(-YAW, Math.atan2(dx, dz)));
    const pitch = Math.min(PITCH, Math.max(-PITCH, Math.atan2(dy, hypot2(dx, dz))));
    const gx = Math.sin(yaw) * Math.cos(pitch),
      gy = Math.sin(pitch),
      gz = Math.cos(yaw) * Math.cos(pitch);
    // The shortest arc from where the head faces now.
    const f = this.f;
    mulVec(f, 0, fk.rotations, this.head * 4, AHEAD, 0);
    const a = this.axis;
    a[0] = f[1] * gz - f[2] * gy;
    a[1] = f[2] * gx - f[0] * gz;
    a[2] = f[0] * gy - f[1] * gx;
    const s = hypot3(a[0], a[1], a[2]);
    if (s < 1e-9) return;
    const angle = Math.atan2(s, f[0] * gx + f[1] * gy + f[2] * gz) * weight;
    for (let c = 0; c < 3; c++) a[c] /= s;
    // A world turn about `a` is a turn about W^-1 a in the neck's frame W: the neck's local
    // rotation takes its share after itself, the head's the rest before its own.
    inv(this.q, 0, fk.rotations, this.neck * 4);
    mulVec(this.local, 0, this.q, 0, a, 0);
    fromAngleAxis(this.turn, 0, angle * NECK_SHARE, this.local, 0);
    mul(pose, this.neck * 4, pose, this.neck * 4, this.turn, 0);
    fromAngleAxis(this.turn, 0, angle * (1 - NECK_SHARE), this.local, 0);
    mul(pose, this.head * 4, this.turn, 0, pose, this.head * 4);
  }
}
