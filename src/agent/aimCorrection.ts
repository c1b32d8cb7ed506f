/**
 * Aim correction, a presentation layer over the displayed pose: once the visible index finger
 * (HandIndex1 to HandIndex4, with the hand shape applied) already points near the target
 * (within AIM_FULL_DEG), the upper arm is turned the rest of the way by IK (rig/aim.ts); beyond
 * AIM_NONE_DEG (at rest, or turned away) nothing changes, and in between the correction fades
 * in. It aims the finger people see, the pointing error of record (docs/contract.md section 6),
 * not the wrist-to-index-base line, which runs about 13 degrees off it. Stateless per frame, so
 * it cannot drift, and it leaves the agent's recurrent state alone: the models still see their
 * own actions. The 15-60 degree band was chosen on the procedural held-out points, measured on
 * the wrist-to-index-base line: a 20-45 band left at most 0.22 degrees but more wrist jerk (126
 * against 104 m/s^3); wider ones (10-60, 15-70) started correcting arms still on their way and
 * moved the apex.
 */
import { aimArm, type AimRay } from '../rig/aim.ts';
import { createPoseBuffers, fkRig, type PoseBuffers } from '../rig/fk.ts';
import type { Arm } from '../rig/objective.ts';
import { applyFraction } from '../rig/pose.ts';
import { inv, mul, normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { handShapeWeight } from './handShape.ts';

export const AIM_FULL_DEG = 15;
export const AIM_NONE_DEG = 60;
/** The visible index finger: from its base to its tip. */
export const FINGER_RAY: AimRay = ['HandIndex1', 'HandIndex4'];

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

/**
 * The correction's weight at a frame: the fade by the finger's error (none past AIM_NONE_DEG,
 * full within AIM_FULL_DEG) times the gesture's progress ramp (the hand shape's, in over the
 * first quarter and out over the last), so that it blends in over the reach and out over the
 * release, never within one step.
 */
export function aimWeight(errorDeg: number, progress: number): number {
  return (
    smoothstep((AIM_NONE_DEG - errorDeg) / (AIM_NONE_DEG - AIM_FULL_DEG)) *
    handShapeWeight(progress)
  );
}

export class AimCorrector {
  private readonly aimed: Float64Array;
  private readonly buffers: PoseBuffers;
  private readonly d = new Float64Array(4);
  private readonly base: Record<Arm, number>;
  private readonly tip: Record<Arm, number>;

  constructor(private readonly rig: Rig) {
    this.aimed = new Float64Array(rig.joints.length * 4);
    this.buffers = createPoseBuffers(rig.joints.length);
    this.base = { left: rig.index('LeftHandIndex1'), right: rig.index('RightHandIndex1') };
    this.tip = { left: rig.index('LeftHandIndex4'), right: rig.index('RightHandIndex4') };
  }

  /** Angle (degrees) between the visible finger (base to tip) and the base-to-target line. */
  errorDeg(pose: Float64Array, arm: Arm, target: ArrayLike<number>): number {
    const p = fkRig(this.rig, pose, this.buffers).positions;
    const b = this.base[arm] * 3,
      t = this.tip[arm] * 3;
    const fx = p[t] - p[b],
      fy = p[t + 1] - p[b + 1],
      fz = p[t + 2] - p[b + 2];
    const gx = target[0] - p[b],
      gy = target[1] - p[b + 1],
      gz = target[2] - p[b + 2];
    const cos =
      (fx * gx + fy * gy + fz * gz) /
      (Math.sqrt(fx * fx + fy * fy + fz * fz) * Math.sqrt(gx * gx + gy * gy + gz * gz));
    return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
  }

  /**
   * Corrects `pose` in place at the gesture's progress t/N; returns the weight applied (0 =
   * untouched, 1 = fully aimed).
   */
  apply(pose: Float64Array, arm: Arm, target: ArrayLike<number>, progress: number): number {
    const weight = aimWeight(this.errorDeg(pose, arm, target), progress);
    if (weight === 0) return 0;
    const joint = this.rig.pointingArm[arm];
    this.aimed.set(pose);
    aimArm(
      this.rig,
      this.aimed,
      arm === 'left' ? 'Left' : 'Right',
      joint,
      target,
      12,
      0.1,
      FINGER_RAY,
    );
    // pose[joint] *= (pose[joint]^-1 aimed[joint])^weight
    inv(this.d, 0, pose, joint * 4);
    mul(this.d, 0, this.d, 0, this.aimed, joint * 4);
    applyFraction(pose, joint * 4, pose, joint * 4, this.d, 0, weight);
    normalize(pose, joint * 4, pose, joint * 4);
    return weight;
  }
}
