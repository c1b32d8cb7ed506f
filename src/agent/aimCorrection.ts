/**
 * Aim correction, a presentation layer over the learned pose: once the learned arm already
 * points near the target (within AIM_FULL_DEG), the upper arm is turned the rest of the way by
 * IK (rig/aim.ts); beyond AIM_NONE_DEG (at rest, or turned away) nothing changes, and in
 * between the correction fades in. Stateless per frame, so it cannot drift, and it leaves the
 * agent's recurrent state alone: the models still see their own actions. The band was chosen
 * on the procedural held-out points with an earlier agent (before session 6; learned: wrist jerk
 * 47 m/s^3, apex error up to 21 degrees): a 20-45 degree band left at most 0.22 degrees and jerk
 * 126; this 15-60 band at most 1.3 degrees and jerk 104; wider bands (10-60, 15-70) started
 * correcting arms still on their way and moved the apex. The shipped agent's apex errors there,
 * uncorrected, are 2.3 to 10.1 degrees (`npx rlanimate eval`).
 */
import { aimArm } from '../rig/aim.ts';
import { createPoseBuffers, fkRig, type PoseBuffers } from '../rig/fk.ts';
import type { Arm } from '../rig/objective.ts';
import { applyFraction } from '../rig/pose.ts';
import { inv, mul, normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';

export const AIM_FULL_DEG = 15;
export const AIM_NONE_DEG = 60;

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

export class AimCorrector {
  private readonly aimed: Float64Array;
  private readonly buffers: PoseBuffers;
  private readonly d = new Float64Array(4);

  constructor(private readonly rig: Rig) {
    this.aimed = new Float64Array(rig.joints.length * 4);
    this.buffers = createPoseBuffers(rig.joints.length);
  }

  /** Angle (degrees) between the hand's ray (wrist to index base) and the index-to-target line. */
  errorDeg(pose: Float64Array, arm: Arm, target: ArrayLike<number>): number {
    const side = arm === 'left' ? 'Left' : 'Right';
    const p = fkRig(this.rig, pose, this.buffers).positions;
    const w = this.rig.index(`${side}Hand`) * 3,
      i = this.rig.index(`${side}HandIndex1`) * 3;
    const h = [p[i] - p[w], p[i + 1] - p[w + 1], p[i + 2] - p[w + 2]];
    const t = [target[0] - p[i], target[1] - p[i + 1], target[2] - p[i + 2]];
    const cos = (h[0] * t[0] + h[1] * t[1] + h[2] * t[2]) / (Math.hypot(...h) * Math.hypot(...t));
    return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
  }

  /** Corrects `pose` in place; returns the weight applied (0 = untouched, 1 = fully aimed). */
  apply(pose: Float64Array, arm: Arm, target: ArrayLike<number>): number {
    const weight = smoothstep(
      (AIM_NONE_DEG - this.errorDeg(pose, arm, target)) / (AIM_NONE_DEG - AIM_FULL_DEG),
    );
    if (weight === 0) return 0;
    const joint = this.rig.pointingArm[arm];
    this.aimed.set(pose);
    aimArm(this.rig, this.aimed, arm === 'left' ? 'Left' : 'Right', joint, target, 12, 0.1);
    // pose[joint] *= (pose[joint]^-1 aimed[joint])^weight
    inv(this.d, 0, pose, joint * 4);
    mul(this.d, 0, this.d, 0, this.aimed, joint * 4);
    applyFraction(pose, joint * 4, pose, joint * 4, this.d, 0, weight);
    normalize(pose, joint * 4, pose, joint * 4);
    return weight;
  }
}
