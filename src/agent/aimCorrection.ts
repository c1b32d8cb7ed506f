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
 *
 * Shown over time (`follow`), the correction does not jump to each frame's aim: a fast reach
 * crosses the fade band in a step or two, and near targets swing the aim quickly, so each arm's
 * shown correction moves toward its aim no faster than a share of the models' own fingertip
 * speed (AIM_SHARE, AIM_CREEP_M), and eases out the same way when a gesture ends or is
 * interrupted. A spring on the correction (critically damped, 1/e in 2.5 steps) spread it as
 * well, but lagged: 0.6 to 0.9 degrees off at the apex, 4.2 in the angry jab.
 */
import { aimArm, type AimRay } from '../rig/aim.ts';
import { createPoseBuffers, fkRig, type PoseBuffers } from '../rig/fk.ts';
import type { Arm } from '../rig/objective.ts';
import { applyFraction } from '../rig/pose.ts';
import { exp, inv, log, mul, normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { handShapeWeight } from './handShape.ts';

export const AIM_FULL_DEG = 15;
export const AIM_NONE_DEG = 60;
/** The visible index finger: from its base to its tip. */
export const FINGER_RAY: AimRay = ['HandIndex1', 'HandIndex4'];

/**
 * How fast the shown correction may change, as the fingertip's travel it adds a step: at most
 * AIM_SHARE of the models' own fingertip step, plus AIM_CREEP_M. Hidden in a fast reach, it
 * closes the last of the gap at about a degree a step once the hand slows. Over probe's 50 aimed
 * targets, a creep of 4 mm left the angry jab 2.9 degrees off at its apex, and a share of 1
 * raised the median speed spike to 1.57.
 */
export const AIM_SHARE = 0.5;
export const AIM_CREEP_M = 0.012;
const ARMS: readonly Arm[] = ['left', 'right'];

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

  /**
   * Per row and arm (index row * 2 + arm, 3 numbers each): the correction shown (scaled
   * axis-angle), and where the models' fingertip was the step before (NaN: not yet seen).
   */
  private shown = new Float64Array(0);
  private lastTip = new Float64Array(0);
  private readonly wanted = new Float64Array(3);
  private readonly q = new Float64Array(4);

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
    const weight = this.aim(pose, arm, target, progress);
    if (weight === 0) return 0;
    const o = this.rig.pointingArm[arm] * 4;
    applyFraction(pose, o, pose, o, this.d, 0, weight);
    normalize(pose, o, pose, o);
    return weight;
  }

  /**
   * The correction as shown over time, for row `row` of a pool or batch (one call a step): each
   * arm's shown correction moves toward the frame's (`apply`'s, for the gesturing `arm` pointing
   * at `target`; none for the other arm, or for either where `target` is null) no faster than the
   * rate limit (AIM_SHARE, AIM_CREEP_M), and the pose is turned by it in place. Allocates nothing
   * once a row has been seen.
   */
  follow(
    pose: Float64Array,
    arm: Arm | null,
    target: ArrayLike<number> | null,
    progress: number,
    row = 0,
  ): void {
    this.reserve(row);
    // The models' own fingertips (a correction of one arm leaves the other's chain as it is).
    const p = fkRig(this.rig, pose, this.buffers).positions;
    for (let a = 0; a < 2; a++) {
      const side = ARMS[a];
      const joint = this.rig.pointingArm[side];
      const o = (row * 2 + a) * 3;
      // The fingertip's step since the last frame, and its reach from the turned joint.
      const tip = this.tip[side] * 3;
      const step = Math.hypot(
        p[tip] - this.lastTip[o],
        p[tip + 1] - this.lastTip[o + 1],
        p[tip + 2] - this.lastTip[o + 2],
      );
      const reach = Math.hypot(
        p[tip] - p[joint * 3],
        p[tip + 1] - p[joint * 3 + 1],
        p[tip + 2] - p[joint * 3 + 2],
      );
      for (let c = 0; c < 3; c++) this.lastTip[o + c] = p[tip + c];
      const weight = side === arm && target ? this.aim(pose, side, target, progress) : 0;
      if (weight > 0) {
        log(this.wanted, 0, this.d, 0);
        for (let c = 0; c < 3; c++) this.wanted[c] *= weight;
      } else this.wanted.fill(0);
      const dx = this.wanted[0] - this.shown[o],
        dy = this.wanted[1] - this.shown[o + 1],
        dz = this.wanted[2] - this.shown[o + 2];
      const gap = Math.hypot(dx, dy, dz);
      const limit = Number.isFinite(step)
        ? (AIM_SHARE * step + AIM_CREEP_M) / Math.max(reach, 0.1)
        : 0;
      const f = gap > limit ? limit / gap : 1;
      this.shown[o] += f * dx;
      this.shown[o + 1] += f * dy;
      this.shown[o + 2] += f * dz;
      if (this.shown[o] === 0 && this.shown[o + 1] === 0 && this.shown[o + 2] === 0) continue;
      exp(this.q, 0, this.shown, o);
      mul(pose, joint * 4, pose, joint * 4, this.q, 0);
      normalize(pose, joint * 4, pose, joint * 4);
    }
  }

  /** Forgets row `row`'s correction (a new agent in a reused row starts with none). */
  reset(row: number): void {
    if ((row + 1) * 6 > this.shown.length) return;
    this.shown.fill(0, row * 6, row * 6 + 6);
    this.lastTip.fill(NaN, row * 6, row * 6 + 6);
  }

  private reserve(row: number): void {
    if ((row + 1) * 6 <= this.shown.length) return;
    const size = Math.max((row + 1) * 6, this.shown.length * 2);
    const shown = new Float64Array(size);
    shown.set(this.shown);
    const lastTip = new Float64Array(size).fill(NaN);
    lastTip.set(this.lastTip);
    this.shown = shown;
    this.lastTip = lastTip;
  }

  /**
   * The frame's correction for `arm`: its weight (returned; 0 leaves `this.d` unset) and, in
   * `this.d`, the pointing joint's full turn onto `target` in its own frame.
   */
  private aim(pose: Float64Array, arm: Arm, target: ArrayLike<number>, progress: number): number {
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
    // d = pose[joint]^-1 aimed[joint]; apply turns pose[joint] by d^weight.
    inv(this.d, 0, pose, joint * 4);
    mul(this.d, 0, this.d, 0, this.aimed, joint * 4);
    return weight;
  }
}
