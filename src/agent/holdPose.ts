/**
 * A point's hold, as shown. The models pause at the hold phase, their recurrent state kept, so
 * that the release that follows is the gesture's own: stepped on with the progress t/N held
 * there, the shipped models do not hold still but carry on into their release (over 1.5 s the
 * fingertip wanders 2.5 to 29 cm, over every point style of the agents trained here). The pose
 * they reached is held instead, with a breath of life in the chest (LIFE_DEG, in over the hold's
 * first second), the pointing arm swung about its shoulder after a moving target, the head and
 * the eyes turned to the target and, with aim correction, the finger put back on it. Over the
 * release's first RELEASE_FADE_S the swing fades out while the models, pointed at the last
 * target, take over.
 */
import { describePose } from '../rig/description.ts';
import { createPoseBuffers, fkRig, type PoseBuffers } from '../rig/fk.ts';
import type { Arm } from '../rig/objective.ts';
import { fromAngleAxis, inv, mul, mulVec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { AimCorrector } from './aimCorrection.ts';
import { GazeLayer } from './gaze.ts';
import { HeadTurn } from './headTurn.ts';

/** The chest's breathing and sway while a point holds, degrees at their widest. */
export const LIFE_DEG = 0.5;
/** Seconds of the release over which a moving target's swing of the arm hands over to the models. */
export const RELEASE_FADE_S = 0.5;
const BREATH_S = 4;
const SWAY_S = 7;

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));
const X_AXIS = Float64Array.of(1, 0, 0);
const Z_AXIS = Float64Array.of(0, 0, 1);

export class HoldPose {
  /** The pose the hold began in, and the target then (the root frame of the point's heading). */
  private readonly start: Float64Array;
  private readonly from = new Float64Array(3);
  private readonly fk: PoseBuffers;
  private readonly headTurn: HeadTurn;
  private readonly gaze: GazeLayer;
  private readonly aim: AimCorrector | null;
  private readonly chest: number;
  private readonly q = new Float64Array(4);
  private readonly r = new Float64Array(4);
  private readonly axis = new Float64Array(3);
  private readonly local = new Float64Array(3);

  constructor(
    private readonly rig: Rig,
    aimCorrection: boolean,
  ) {
    this.start = new Float64Array(rig.joints.length * 4);
    this.fk = createPoseBuffers(rig.joints.length);
    this.headTurn = new HeadTurn(rig);
    this.gaze = new GazeLayer(rig);
    this.aim = aimCorrection ? new AimCorrector(rig) : null;
    this.chest = rig.index('Spine2');
  }

  /** The hold begins: `pose` (the point's at its hold phase) aimed at `target`. */
  begin(pose: Float64Array, target: ArrayLike<number>): void {
    this.start.set(pose);
    for (let c = 0; c < 3; c++) this.from[c] = target[c];
    this.aim?.reset(0);
  }

  /** Whether `target` is elsewhere than where the hold began. */
  moved(target: ArrayLike<number>): boolean {
    return target[0] !== this.from[0] || target[1] !== this.from[1] || target[2] !== this.from[2];
  }

  /**
   * Hold step `k` (1, 2, ...) at the progress `progress`, pointing `arm` at `target`: into `out`,
   * and its description into `description`.
   */
  hold(
    out: Float64Array,
    description: Float64Array,
    arm: Arm,
    target: ArrayLike<number>,
    k: number,
    fps: number,
    progress: number,
  ): void {
    out.set(this.start);
    this.breathe(out, k / fps);
    this.swing(out, arm, target, 1);
    this.headTurn.apply(out, fkRig(this.rig, out, this.fk), target, 1);
    this.gaze.apply(out, fkRig(this.rig, out, this.fk), target, 1);
    this.aim?.follow(out, arm, target, progress);
    describePose(this.rig, fkRig(this.rig, out, this.fk), description);
  }

  /**
   * Release step `k` (1, 2, ...) of a hold whose target moved: the models' `pose` (and its
   * `description`), in place, with the hold's swing faded by the release's first RELEASE_FADE_S.
   */
  release(
    pose: Float64Array,
    description: Float64Array,
    arm: Arm,
    target: ArrayLike<number>,
    k: number,
    fps: number,
    progress: number,
  ): void {
    const w = 1 - smoothstep(k / (RELEASE_FADE_S * fps));
    if (w <= 0 || !this.moved(target)) return;
    this.swing(pose, arm, target, w);
    this.aim?.follow(pose, arm, target, progress);
    describePose(this.rig, fkRig(this.rig, pose, this.fk), description);
  }

  /** The chest's breath (a slow pitch) and sway (a slower roll), in over the first second. */
  private breathe(out: Float64Array, seconds: number): void {
    const a = (LIFE_DEG * Math.PI) / 180;
    const ramp = smoothstep(seconds);
    const j = this.chest * 4;
    fromAngleAxis(this.q, 0, a * ramp * Math.sin((2 * Math.PI * seconds) / BREATH_S), X_AXIS, 0);
    mul(out, j, out, j, this.q, 0);
    fromAngleAxis(this.q, 0, a * ramp * Math.sin((2 * Math.PI * seconds) / SWAY_S), Z_AXIS, 0);
    mul(out, j, out, j, this.q, 0);
  }

  /**
   * Turns the pointing arm about its shoulder by `w` of the turn that takes the direction of the
   * hold's first target (seen from the shoulder) to that of `target`.
   */
  private swing(out: Float64Array, arm: Arm, target: ArrayLike<number>, w: number): void {
    if (!this.moved(target)) return;
    const j = this.rig.pointingArm[arm];
    const fk = fkRig(this.rig, out, this.fk);
    const p = fk.positions;
    let ux = this.from[0] - p[j * 3],
      uy = this.from[1] - p[j * 3 + 1],
      uz = this.from[2] - p[j * 3 + 2];
    let vx = target[0] - p[j * 3],
      vy = target[1] - p[j * 3 + 1],
      vz = target[2] - p[j * 3 + 2];
    const nu = Math.hypot(ux, uy, uz),
      nv = Math.hypot(vx, vy, vz);
    if (nu < 1e-6 || nv < 1e-6) return;
    ux /= nu;
    uy /= nu;
    uz /= nu;
    vx /= nv;
    vy /= nv;
    vz /= nv;
    const a = this.axis;
    a[0] = uy * vz - uz * vy;
    a[1] = uz * vx - ux * vz;
    a[2] = ux * vy - uy * vx;
    const s = Math.hypot(a[0], a[1], a[2]);
    if (s < 1e-9) return;
    for (let c = 0; c < 3; c++) a[c] /= s;
    const angle = Math.atan2(s, ux * vx + uy * vy + uz * vz) * w;
    // A world turn about `a` is a turn about W^-1 a after the joint's own rotation W.
    inv(this.r, 0, fk.rotations, j * 4);
    mulVec(this.local, 0, this.r, 0, a, 0);
    fromAngleAxis(this.q, 0, angle, this.local, 0);
    mul(out, j * 4, out, j * 4, this.q, 0);
  }
}
