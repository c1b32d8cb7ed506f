/**
 * Drives any Mixamo-rigged skeleton from the canonical (normalised) pose, the technique of
 * three-vrm's VRMHumanoidRig: each real bone's world rotation is the canonical joint's global
 * rotation times a constant rest correction, which also aligns the canonical bone direction with
 * the real one, so characters whose rest pose is not an exact T-pose still point where the
 * canonical rig points. Bones are found by name, whatever their prefix or naming scheme
 * (three/boneNames.ts); fingers that end at Index3 get a tip on the line of their last segment
 * (three/fingerTips.ts). `read` is the inverse: the pose the bones are in (an AnimationMixer's,
 * say) as canonical local rotations. `update(pose, heading)` also turns the character about its
 * own up axis by an agent's heading (agent/turning.ts). `show(agent)` does both from an agent and
 * finishes its points on the character's own finger (three/fingerAim.ts); `targetFromWorld` and
 * `targetToWorld` convert between the world and the agent's frame, which is the character's own:
 * its hips at the origin, its facing when bound, scaled from its hip height to the rig's.
 * Nothing allocates per frame.
 */
import { Object3D, Quaternion, Vector3 } from 'three';
import type { GestureAgent } from '../agent/gestureAgent.ts';
import { inv, mul, normalize, type Vec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { findSkeleton } from './boneNames.ts';
import { EXTENDED_TIP, extendFingerTips } from './fingerTips.ts';
import { FingerAim } from './fingerAim.ts';

/** Joints a character must have to point and wave. */
export const REQUIRED_BONES = [
  'Hips',
  'Spine',
  'LeftArm',
  'LeftForeArm',
  'LeftHand',
  'RightArm',
  'RightForeArm',
  'RightHand',
];

const _q = new Quaternion();
const _v = new Vector3();
const _turn = new Quaternion();
const UP = new Vector3(0, 1, 0);
const _inverse = new Float64Array(4);
const IDENTITY = [1, 0, 0, 0];

export interface BoundJoint {
  joint: number;
  bone: Object3D;
  /** Index (into `joints`) of the nearest bound ancestor, -1 for the root. */
  parent: number;
  /** World rotation = canonical global rotation * correction. */
  correction: Quaternion;
  /** For the root: the rest world rotation of the bone's parent (model space). */
  parentRest: Quaternion;
}

export class MixamoBinding {
  readonly joints: BoundJoint[] = [];
  readonly missing: string[] = [];
  /** Index fingertips the character lacked, added under its Index3 (three/fingerTips.ts). */
  readonly extendedTips: string[] = [];
  private readonly global: Float64Array;
  private readonly world: Quaternion[];
  /** Slot in `joints` of each rig joint, -1 where the character lacks it. */
  private readonly slotOf: Int32Array;
  /** The heading the root is turned by, from the rotation it had when bound. */
  private heading = 0;
  /** The hips at rest in the root's own frame, and the scale from that frame to the rig's metres. */
  private readonly hips = new Vector3();
  private readonly toRig: number;
  private fingerAim: FingerAim | null = null;

  /** Binds `root` (a loaded character or the default mannequin) in its current, rest pose. */
  constructor(
    readonly rig: Rig,
    readonly root: Object3D,
  ) {
    const match = findSkeleton(rig.joints, root);
    const bones = new Map<string, Object3D>();
    match?.nodes.forEach((node, j) => node && bones.set(rig.joints[j], node));
    for (const required of REQUIRED_BONES) {
      if (!bones.has(required))
        throw new Error(
          `not a Mixamo character: no bone named ${required} (with any mixamorig prefix)`,
        );
    }
    root.updateWorldMatrix(true, true);
    extendFingerTips(rig, bones, match!.prefix);
    for (const [name, bone] of bones) if (bone.userData[EXTENDED_TIP]) this.extendedTips.push(name);
    const rootInv = new Quaternion();
    root.getWorldQuaternion(rootInv).invert();
    const slot = new Map<number, number>();
    rig.joints.forEach((name, j) => {
      const bone = bones.get(name);
      if (!bone) {
        this.missing.push(name);
        return;
      }
      let p = rig.parents[j];
      while (p >= 0 && !slot.has(p)) p = rig.parents[p];
      const restWorld = bone.getWorldQuaternion(new Quaternion()).premultiply(rootInv);
      const correction = restWorld.clone();
      // Align the canonical bone direction with the real one at rest.
      const child = rig.parents.findIndex(
        (q, k) => q === j && bones.has(rig.joints[k]) && !rig.joints[k].includes('Thumb'),
      );
      if (child >= 0) {
        const canonical = new Vector3().fromArray(rig.offsets, child * 3).normalize();
        const a = bones.get(rig.joints[child])!.getWorldPosition(new Vector3());
        const b = bone.getWorldPosition(new Vector3());
        const real = a.sub(b).applyQuaternion(rootInv);
        if (real.lengthSq() > 1e-12) {
          const align = new Quaternion().setFromUnitVectors(canonical, real.normalize());
          correction.premultiply(align.invert());
        }
      }
      const parentRest = new Quaternion();
      if (bone.parent) bone.parent.getWorldQuaternion(parentRest).premultiply(rootInv);
      slot.set(j, this.joints.length);
      this.joints.push({
        joint: j,
        bone,
        parent: p >= 0 ? slot.get(p)! : -1,
        correction,
        parentRest,
      });
    });
    this.global = new Float64Array(rig.joints.length * 4);
    this.world = this.joints.map(() => new Quaternion());
    this.slotOf = Int32Array.from(rig.joints, (_, j) => slot.get(j) ?? -1);
    root.worldToLocal(bones.get('Hips')!.getWorldPosition(this.hips));
    this.toRig = rig.rootHeight / this.hips.y;
  }

  /**
   * Poses the character as `agent` shows it (its displayPose and displayHeading) and finishes a
   * point on the character's own finger, which then points as the canonical rig's does: on the
   * target with the pool's aimCorrection. Once a frame, after pool.update().
   */
  show(agent: GestureAgent): void {
    if (agent.rig !== this.rig) throw new Error('the binding and the agent are on different rigs');
    this.update(agent.displayPose, agent.displayHeading);
    this.fingerAim ??= new FingerAim(this, this.targetToWorld);
    this.fingerAim.finish(agent, 1);
  }

  /**
   * A world point as a point's target in the agent's frame (its root frame at heading 0): metres
   * of the rig from the character's hips, +Z its facing when bound, scaled by the rig's hip height
   * over the character's. Allocates the array it returns, unless given `out`.
   */
  targetFromWorld(world: Vector3, out: number[] = [0, 0, 0]): [number, number, number] {
    this.checkStanding();
    this.root.updateWorldMatrix(true, false);
    const p = this.root.worldToLocal(_v.copy(world));
    // Back from the heading the root is turned by to the frame it had when bound.
    const c = Math.cos(this.heading),
      s = Math.sin(this.heading);
    const x = p.x * c + p.z * s,
      z = -p.x * s + p.z * c;
    out[0] = (x - this.hips.x) * this.toRig;
    out[1] = (p.y - this.hips.y) * this.toRig;
    out[2] = (z - this.hips.z) * this.toRig;
    return out as [number, number, number];
  }

  /** The inverse of targetFromWorld, into `out` (a TargetToWorld for FingerAim); allocates nothing. */
  readonly targetToWorld = (target: ArrayLike<number>, out: Vector3): Vector3 => {
    this.checkStanding();
    const x = target[0] / this.toRig + this.hips.x,
      z = target[2] / this.toRig + this.hips.z;
    const c = Math.cos(this.heading),
      s = Math.sin(this.heading);
    out.set(x * c - z * s, target[1] / this.toRig + this.hips.y, x * s + z * c);
    this.root.updateWorldMatrix(true, false);
    return this.root.localToWorld(out);
  };

  /** The agent's frame needs the hips above the root's origin, where the feet stand. */
  private checkStanding(): void {
    if (!(this.hips.y > 0))
      throw new Error(
        `the character's hips are not above its root (${this.hips.y} on the root's up axis): stand it with its feet at the root's origin`,
      );
  }

  /**
   * Poses the character from canonical local rotations [J * 4] ([w, x, y, z]), and turns it to
   * `heading` (an agent's displayHeading) where one is given.
   */
  update(local: Vec, heading?: number): void {
    if (heading !== undefined) this.applyHeading(heading);
    const rig = this.rig;
    const g = this.global;
    // Canonical global rotations (rotations only: the root stays where the character stands).
    for (let j = 0; j < rig.parents.length; j++) {
      const p = rig.parents[j];
      if (p < 0) for (let c = 0; c < 4; c++) g[j * 4 + c] = local[j * 4 + c];
      else mul(g, j * 4, g, p * 4, local, j * 4);
    }
    for (let k = 0; k < this.joints.length; k++) {
      const b = this.joints[k];
      const o = b.joint * 4;
      const w = this.world[k].set(g[o + 1], g[o + 2], g[o + 3], g[o]).multiply(b.correction);
      // local = parentWorld^-1 * world
      if (b.parent < 0) _q.copy(b.parentRest).invert();
      else _q.copy(this.world[b.parent]).invert();
      b.bone.quaternion.copy(_q.multiply(w));
    }
  }

  /**
   * The character's current pose as canonical local rotations [J * 4] ([w, x, y, z]): the
   * inverse of update(), so update(read()) leaves every bound bone where it was. A joint the
   * character lacks takes its rotation from `fallback` (a canonical pose; the identity where
   * omitted). Allocates nothing.
   */
  read(out: Float64Array, fallback?: Vec): Float64Array {
    const rig = this.rig;
    const g = this.global;
    for (let j = 0; j < rig.parents.length; j++) {
      const o = j * 4;
      const k = this.slotOf[j];
      const p = rig.parents[j];
      if (k < 0) {
        if (fallback) for (let c = 0; c < 4; c++) out[o + c] = fallback[o + c];
        else out.set(IDENTITY, o);
        if (p < 0) for (let c = 0; c < 4; c++) g[o + c] = out[o + c];
        else mul(g, o, g, p * 4, out, o);
        continue;
      }
      const b = this.joints[k];
      // world = parentWorld * local; canonical global = world * correction^-1
      const w = this.world[k].copy(b.parent < 0 ? b.parentRest : this.world[b.parent]);
      w.multiply(b.bone.quaternion);
      _q.copy(b.correction).invert().premultiply(w);
      g[o] = _q.w;
      g[o + 1] = _q.x;
      g[o + 2] = _q.y;
      g[o + 3] = _q.z;
      if (p < 0) for (let c = 0; c < 4; c++) out[o + c] = g[o + c];
      else {
        inv(_inverse, 0, g, p * 4);
        mul(out, o, _inverse, 0, g, o);
      }
      normalize(out, o, out, o);
      if (out[o] < 0) for (let c = 0; c < 4; c++) out[o + c] = -out[o + c];
    }
    return out;
  }

  /**
   * Turns the root about its own up axis to `heading` (radians from the rotation it had when
   * bound; positive turns its ahead, +Z, toward its left, +X). Only the change since the last
   * heading applied is turned by, so a rotation the embedder gives the root itself is kept.
   */
  applyHeading(heading: number): void {
    if (!Number.isFinite(heading))
      throw new Error(`heading must be a finite number, not ${heading}`);
    const d = heading - this.heading;
    if (d === 0) return;
    this.root.quaternion.multiply(_turn.setFromAxisAngle(UP, d));
    this.heading = heading;
  }

  /** World position of a bound joint after the scene's matrices are updated. */
  worldPosition(name: string, out: Vector3): Vector3 {
    const b = this.joints.find((j) => this.rig.joints[j.joint] === name);
    if (!b) throw new Error(`the character has no ${name} bone`);
    return b.bone.getWorldPosition(out);
  }
}
