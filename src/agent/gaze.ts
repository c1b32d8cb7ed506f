/**
 * Gaze, a presentation layer like the hand shape: the eyes are not in the action (the models
 * turn the head and neck), so the runtime turns each eye bone towards what the gesture is about
 * (the pointing target; while waving, the person waved at, GAZE_AHEAD_M straight ahead at eye
 * height), within GAZE_LIMIT_DEG of the head's own direction, weighted like the hand shape.
 */
import type { PoseBuffers } from '../rig/fk.ts';
import { hypot3 } from '../rig/hypot.ts';
import { inv, mulVec, type Vec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { blendPoses } from '../rig/pose.ts';

export const GAZE_LIMIT_DEG = 35;
export const GAZE_AHEAD_M = 2;

export class GazeLayer {
  private readonly eyes: { joint: number; only: Int32Array; parent: number; axis: Float64Array }[];
  private readonly q = new Float64Array(4);
  private readonly v = new Float64Array(3);
  private readonly look = new Float64Array(3);
  private readonly want: Float64Array;

  constructor(rig: Rig) {
    this.eyes = [];
    rig.effectorJoints.forEach((j, e) => {
      if (!/Eye$/.test(rig.joints[j])) return;
      this.eyes.push({
        joint: j,
        only: Int32Array.of(j),
        parent: rig.parents[j],
        axis: rig.effectorAxes.slice(e * 3, e * 3 + 3),
      });
    });
    this.want = Float64Array.from(rig.neutral);
  }

  /**
   * Turns the eyes in `pose` (in place). `fk` holds the FK of `pose` (root frame); `target` is a
   * point in the root frame, or null for straight ahead; `weight` in [0, 1].
   */
  apply(pose: Vec, fk: PoseBuffers, target: ArrayLike<number> | null, weight: number): void {
    if (weight <= 0) return;
    for (let e = 0; e < this.eyes.length; e++) {
      const eye = this.eyes[e];
      const o = eye.joint * 3;
      const p = fk.positions;
      if (target) for (let c = 0; c < 3; c++) this.look[c] = target[c] - p[o + c];
      else {
        this.look[0] = this.look[1] = 0;
        this.look[2] = GAZE_AHEAD_M;
      }
      // Into the parent's (the head's) frame, where the eye's local rotation lives.
      inv(this.q, 0, fk.rotations, eye.parent * 4);
      mulVec(this.v, 0, this.q, 0, this.look, 0);
      const n = hypot3(this.v[0], this.v[1], this.v[2]);
      if (n < 1e-6) continue;
      // The shortest arc from the eye's forward axis a to the look direction d, capped.
      const a = eye.axis;
      const d0 = this.v[0] / n,
        d1 = this.v[1] / n,
        d2 = this.v[2] / n;
      const x = a[1] * d2 - a[2] * d1,
        y = a[2] * d0 - a[0] * d2,
        z = a[0] * d1 - a[1] * d0;
      const s = hypot3(x, y, z);
      const angle = Math.min(
        Math.atan2(s, a[0] * d0 + a[1] * d1 + a[2] * d2),
        (GAZE_LIMIT_DEG * Math.PI) / 180,
      );
      const k = eye.joint * 4,
        w = this.want;
      if (s < 1e-9) {
        w[k] = 1;
        w[k + 1] = w[k + 2] = w[k + 3] = 0;
      } else {
        const h = Math.sin(angle / 2) / s;
        w[k] = Math.cos(angle / 2);
        w[k + 1] = x * h;
        w[k + 2] = y * h;
        w[k + 3] = z * h;
      }
      // From the eye's own rotation in `pose` (the stance's), in place.
      blendPoses(pose, this.want, weight, pose, eye.only);
    }
  }
}
