/**
 * Finger aim: the aim correction's last step, on the character's own bones. The agent's aim
 * correction (agent/aimCorrection.ts) turns the canonical rig's visible finger onto the target,
 * but a character with its own proportions and finger bones, posed by the same rotations, points
 * its own finger a few degrees off (its finger base sits elsewhere, its Index1 to Index4 line runs
 * otherwise). After the binding has posed it, this turns the pointing upper arm so that the
 * character's finger (Index1 to Index4; where it has no Index4, to the tip the binding adds along
 * its last segment, three/fingerTips.ts) misses the target as the
 * canonical finger does: onto it at the hold, where the canonical finger is on it. The turn is
 * weighted by the correction's weight (aimWeight: its fade by the canonical finger's error in the
 * pose shown, and the gesture's progress ramp) times the agent's share of the pose, so a frame the correction leaves alone
 * is left alone here too. A display layer: the agent's poses and what the models see are
 * untouched. Allocates nothing.
 */
import { Quaternion, Vector3, type Object3D } from 'three';
import { aimWeight } from '../agent/aimCorrection.ts';
import type { GestureAgent } from '../agent/gestureAgent.ts';
import { createPoseBuffers, fkRig, type PoseBuffers } from '../rig/fk.ts';
import type { Arm, Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';

/** What the finish reads of a binding (a MixamoBinding, which owns one: no import back to it). */
export interface BoundBones {
  readonly rig: Rig;
  readonly root: Object3D;
  readonly joints: readonly { readonly joint: number; readonly bone: Object3D }[];
}

/** Where a point's target (the agent's root frame at heading 0) is in the world, written to `out`. */
export type TargetToWorld = (target: ArrayLike<number>, out: Vector3) => Vector3;

/** Swings about the shoulder: each moves the finger's base, so the aim is taken again from there. */
const ITERATIONS = 3;

interface ArmBones {
  upper: Object3D;
  base: Object3D;
  tip: Object3D;
  /** Canonical joints of the visible finger: base and tip. */
  baseJoint: number;
  tipJoint: number;
}

export class FingerAim {
  private readonly arms: Record<Arm, ArmBones | null>;
  private readonly fk: PoseBuffers;
  private readonly embedded = new Float64Array(3);
  private readonly target = new Vector3();
  private readonly shoulder = new Vector3();
  private readonly base = new Vector3();
  private readonly tip = new Vector3();
  private readonly from = new Vector3();
  private readonly to = new Vector3();
  private readonly miss = new Quaternion();
  private readonly root = new Quaternion();
  private readonly turn = new Quaternion();
  private readonly world = new Quaternion();
  private readonly start = new Quaternion();
  private share = 0;
  private progress = 0;
  private heading = 0;
  private weight = 0;

  constructor(
    readonly binding: BoundBones,
    private readonly toWorld: TargetToWorld,
  ) {
    const rig = binding.rig;
    const bone = (name: string) =>
      binding.joints.find((b) => rig.joints[b.joint] === name)?.bone ?? null;
    const armOf = (arm: Arm): ArmBones | null => {
      const side = arm === 'left' ? 'Left' : 'Right';
      const upper = bone(rig.joints[rig.pointingArm[arm]]);
      const base = bone(`${side}HandIndex1`);
      const tipName = bone(`${side}HandIndex4`) ? `${side}HandIndex4` : `${side}HandIndex3`;
      const tip = bone(tipName);
      if (!upper || !base || !tip) return null;
      // The canonical finger is measured as the agent's correction measures it: Index1 to Index4.
      return {
        upper,
        base,
        tip,
        baseJoint: rig.index(`${side}HandIndex1`),
        tipJoint: rig.index(`${side}HandIndex4`),
      };
    };
    this.arms = { left: armOf('left'), right: armOf('right') };
    this.fk = createPoseBuffers(rig.joints.length);
  }

  /**
   * After binding.update() with the agent's displayPose: finishes the agent's active point, once
   * its turn is done, at `share` of the character's pose. Returns the weight applied (0: none).
   */
  finish(agent: GestureAgent, share: number): number {
    const a = agent.active;
    // While a point turns to its target the character faces between headings, away from it.
    if (!a || a.turned < a.turnFrames) return 0;
    return this.apply(agent.displayPose, a.gesture, a.heading ?? 0, share, a.t / a.frames);
  }

  /**
   * After binding.update(): finishes the point `gesture` (its target in the root frame of
   * `heading`, as a Gesture's is) that `pose` (the agent's displayPose) shows at `share` of the
   * character's pose. Returns the weight the turn was applied at (0: nothing changed).
   */
  apply(
    pose: Float64Array,
    gesture: Gesture,
    heading: number,
    share: number,
    progress: number,
  ): number {
    if (gesture.type !== 'point' || !(share > 0)) return 0;
    const arm = this.arms[gesture.arm];
    if (!arm) return 0;
    this.share = share;
    this.progress = progress;
    this.heading = heading;
    this.measureMiss(arm, pose, gesture.target);
    if (this.weight === 0) return 0;
    this.start.copy(arm.upper.quaternion);
    for (let i = 0; i < ITERATIONS; i++) this.swing(arm);
    this.blend(arm.upper);
    return this.weight;
  }

  // The steps pass their numbers through fields: a number handed to or returned from a call V8
  // does not inline is boxed, an allocation every frame.

  /** The canonical finger's miss (world) and the weight; the target in the world. */
  private measureMiss(arm: ArmBones, pose: Float64Array, t: ArrayLike<number>): void {
    // In the pose shown, in the agent's frame (the root's axes).
    const p = fkRig(this.binding.rig, pose, this.fk).positions;
    const b = arm.baseJoint * 3,
      k = arm.tipJoint * 3;
    const from = this.from,
      to = this.to;
    from.x = t[0] - p[b];
    from.y = t[1] - p[b + 1];
    from.z = t[2] - p[b + 2];
    to.x = p[k] - p[b];
    to.y = p[k + 1] - p[b + 1];
    to.z = p[k + 2] - p[b + 2];
    from.normalize();
    to.normalize();
    const cos = Math.min(1, Math.max(-1, from.x * to.x + from.y * to.y + from.z * to.z));
    const errorDeg = (Math.acos(cos) * 180) / Math.PI;
    this.weight = this.share * aimWeight(errorDeg, this.progress);
    if (this.weight === 0) return;
    this.binding.root.getWorldQuaternion(this.root);
    this.miss.setFromUnitVectors(from, to).premultiply(this.root);
    this.miss.multiply(this.root.invert());
    // The target in the world: back from the heading's frame to the frame at heading 0.
    const c = Math.cos(this.heading),
      s = Math.sin(this.heading);
    const e = this.embedded;
    e[0] = t[0] * c + t[2] * s;
    e[1] = t[1];
    e[2] = -t[0] * s + t[2] * c;
    this.toWorld(e, this.target);
  }

  /**
   * One swing of the upper arm about the shoulder: where the finger reaches as far out as the
   * target onto where it should reach (the target's direction from the finger's base, turned by
   * the canonical finger's miss). Swinging the reach rather than turning the finger's own
   * direction moves the base less, so the aim closes in fewer passes.
   */
  private swing(arm: ArmBones): void {
    const upper = arm.upper;
    upper.updateWorldMatrix(true, true);
    const sh = upper.getWorldPosition(this.shoulder);
    const base = arm.base.getWorldPosition(this.base);
    const tip = arm.tip.getWorldPosition(this.tip);
    const to = this.to.copy(this.target).sub(base).applyQuaternion(this.miss).add(base).sub(sh);
    const fx = tip.x - base.x,
      fy = tip.y - base.y,
      fz = tip.z - base.z;
    const gx = this.target.x - base.x,
      gy = this.target.y - base.y,
      gz = this.target.z - base.z;
    const f = Math.sqrt((gx * gx + gy * gy + gz * gz) / (fx * fx + fy * fy + fz * fz));
    const from = this.from;
    from.x = base.x + fx * f - sh.x;
    from.y = base.y + fy * f - sh.y;
    from.z = base.z + fz * f - sh.z;
    this.turn.setFromUnitVectors(from.normalize(), to.normalize());
    // A world turn of the bone, as a local one: local' = local * (world^-1 turn world).
    upper.getWorldQuaternion(this.world);
    this.turn.premultiply(this.root.copy(this.world).invert()).multiply(this.world);
    upper.quaternion.multiply(this.turn);
  }

  /** The bone from its bound rotation (`start`) toward the aimed one, by the weight (a slerp). */
  private blend(upper: Object3D): void {
    const a = this.start,
      q = upper.quaternion;
    let cos = a.x * q.x + a.y * q.y + a.z * q.z + a.w * q.w;
    const sign = cos < 0 ? -1 : 1;
    cos *= sign;
    const w = this.weight;
    let ka = 1 - w,
      kq = w * sign;
    if (cos < 0.9999) {
      const angle = Math.acos(cos),
        sin = Math.sin(angle);
      ka = Math.sin((1 - w) * angle) / sin;
      kq = (Math.sin(w * angle) / sin) * sign;
    }
    q.set(a.x * ka + q.x * kq, a.y * ka + q.y * kq, a.z * ka + q.z * kq, a.w * ka + q.w * kq);
    q.normalize();
    upper.updateWorldMatrix(false, true);
  }
}
