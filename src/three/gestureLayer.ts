/**
 * Gestures over an idle. Each frame the character's AnimationMixer poses it (an idle clip, or any
 * clip), then the agent's pose is laid over the joints the agent moves (spine, neck and head,
 * arms, the gesturing hand's fingers, the eyes) with a weight that rises over the gesture's first
 * `blendSeconds` and falls over its last, handing the character back to the clip. The blend runs
 * on the gesture's own clock (its steps at the models' rate), so a slow display that drops time
 * still shows it over the same part of the gesture.
 * Gestures begun through the layer start from the pose the character is shown in, read back from
 * its bones (MixamoBinding.read), so the agent takes over without a jump.
 *
 * The agent's poses have the hips folded into the spine and legs (docs/contract.md, "Clips"):
 * the clip's pose is folded the same way, blended, and unfolded under the clip's own hips, so the
 * legs and hips keep playing the clip while the upper body follows the agent; while the agent
 * turns, the legs step as its turn has them (agent.legWeight) and are handed back to the clip.
 *
 * With `fingerAim`, a point is finished on the character's own finger (three/fingerAim.ts): the
 * agent's aim correction aims the canonical rig's finger, which a character of other proportions
 * misses by a few degrees.
 */
import type { AnimationMixer, Quaternion } from 'three';
import type { GestureAgent, PointOptions, WaveOptions } from '../agent/pool.ts';
import { rigTurns } from '../agent/turnMotion.ts';
import type { Gesture } from '../rig/objective.ts';
import { blendPoses, foldHips } from '../rig/pose.ts';
import { inv, mul } from '../rig/quat.ts';
import { FingerAim, type TargetToWorld } from './fingerAim.ts';
import type { MixamoBinding } from './MixamoBinding.ts';

/** Default blend time in and out, seconds. */
export const BLEND_SECONDS = 0.25;

export interface GestureLayerOptions {
  /** Seconds of the gesture (its steps at the models' rate) the weight takes to rise, and to fall. */
  blendSeconds?: number;
  /**
   * Where a point's target (the agent's root frame) is in the world. With it, a point shown with
   * the pool's `aimCorrection` is finished on the character's own finger; leave it out where
   * aimCorrection is off, to show the models' own pointing.
   */
  fingerAim?: TargetToWorld;
}

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

export class GestureLayer {
  readonly blendSeconds: number;
  /** The bones' rotations as the mixer left them, put back before its next update. */
  private readonly mixerPose: Quaternion[];
  private overwritten = false;
  private ramp = 0;
  /** The gesture the ramp follows, and its steps when last seen. */
  private followed: object | null = null;
  private followedSteps = 0;
  private readonly clip: Float64Array;
  private readonly shown: Float64Array;
  private readonly root: number;
  private readonly rootChildren: number[];
  private readonly hips = new Float64Array(4);
  private readonly fingerAim: FingerAim | null;
  private readonly legJoints: Int32Array;

  constructor(
    readonly binding: MixamoBinding,
    readonly mixer: AnimationMixer,
    readonly agent: GestureAgent,
    options: GestureLayerOptions = {},
  ) {
    this.blendSeconds = options.blendSeconds ?? BLEND_SECONDS;
    if (!(this.blendSeconds > 0))
      throw new Error(`blendSeconds must be a positive number, not ${options.blendSeconds}`);
    if (binding.rig !== agent.rig)
      throw new Error('the binding and the agent are on different rigs');
    const rig = binding.rig;
    // The clip's pose from the start, so a gesture begun before the first update() starts from
    // it, not from the bind pose.
    mixer.update(0);
    this.mixerPose = binding.joints.map((b) => b.bone.quaternion.clone());
    this.clip = new Float64Array(rig.joints.length * 4);
    this.shown = new Float64Array(rig.joints.length * 4);
    this.root = rig.parents.indexOf(-1);
    this.rootChildren = [...rig.parents.keys()].filter((j) => rig.parents[j] === this.root);
    this.fingerAim = options.fingerAim ? new FingerAim(binding, options.fingerAim) : null;
    this.legJoints = rigTurns(rig).legs;
  }

  /** How much of the shown pose is the agent's, 0 (the clip alone) to 1. */
  get weight(): number {
    return smoothstep(this.ramp);
  }

  /** The pose the character is shown in, as canonical local rotations [J * 4] (hips unfolded). */
  shownPose(
    out: Float64Array = new Float64Array(this.binding.rig.joints.length * 4),
  ): Float64Array {
    return this.binding.read(out, this.agent.stance);
  }

  /** agent.point from the shown pose (unless options.startPose says otherwise, or it queues). */
  point(options: PointOptions, queue = false): Gesture {
    return this.agent.point(this.fromShownPose(options, queue), queue);
  }

  /** agent.wave from the shown pose (unless options.startPose says otherwise, or it queues). */
  wave(options: WaveOptions, queue = false): Gesture {
    return this.agent.wave(this.fromShownPose(options, queue), queue);
  }

  /**
   * Once a frame, after pool.update(): turns the character to the agent's displayHeading,
   * advances the mixer by `deltaSeconds`, then lays the agent's displayPose over the clip's
   * pose at the current weight. Allocates nothing.
   */
  update(deltaSeconds: number): void {
    const bones = this.binding.joints;
    // The mixer writes only the values that changed since it last wrote: put back what it
    // wrote, so bones it leaves alone do not keep the agent's pose.
    if (this.overwritten)
      for (let k = 0; k < bones.length; k++) bones[k].bone.quaternion.copy(this.mixerPose[k]);
    this.overwritten = false;
    // The character turns with the agent whatever share of the pose is the agent's.
    this.binding.applyHeading(this.agent.displayHeading);
    this.mixer.update(deltaSeconds);
    this.advanceRamp(deltaSeconds);
    const w = this.weight;
    if (w === 0) return;
    for (let k = 0; k < bones.length; k++) this.mixerPose[k].copy(bones[k].bone.quaternion);
    const rig = this.binding.rig;
    this.binding.read(this.clip, this.agent.stance);
    for (let c = 0; c < 4; c++) this.hips[c] = this.clip[this.root * 4 + c];
    foldHips(rig, this.clip, this.shown);
    blendPoses(this.shown, this.agent.displayPose, w, this.shown, this.agent.movingJoints);
    // While the agent turns, its feet step: the legs are the turn's by its weight.
    const legs = this.agent.legWeight;
    if (legs > 0) blendPoses(this.shown, this.agent.displayPose, legs, this.shown, this.legJoints);
    // Unfold under the clip's hips: child = hips^-1 * folded child.
    inv(this.hips, 0, this.hips, 0);
    for (const c of this.rootChildren) mul(this.shown, c * 4, this.hips, 0, this.shown, c * 4);
    for (let c = 0; c < 4; c++) this.shown[this.root * 4 + c] = this.clip[this.root * 4 + c];
    this.binding.update(this.shown);
    this.overwritten = true;
    this.fingerAim?.finish(this.agent, w);
  }

  /**
   * The ramp rises by the gesture's steps since the last frame (a gesture that interrupts another
   * carries on from the weight it finds) and is held under the steps left; with no gesture it
   * falls with the display's time.
   */
  private advanceRamp(deltaSeconds: number): void {
    const a = this.agent.active;
    const blendSteps = this.blendSeconds * this.agent.rig.fps;
    if (!a) {
      this.followed = null;
      this.ramp = Math.max(
        0,
        this.ramp - (Math.max(0, deltaSeconds) * this.agent.rig.fps) / blendSteps,
      );
      return;
    }
    // A turn's steps count: the upper body leads the turn before the gesture's own steps.
    const steps = a.t + a.turned;
    const advanced = a === this.followed ? steps - this.followedSteps : steps;
    this.followed = a;
    this.followedSteps = steps;
    const left = Math.max(0, (a.frames - a.t) / blendSteps);
    this.ramp = Math.min(1, left, this.ramp + Math.max(0, advanced) / blendSteps);
  }

  private fromShownPose<T extends { startPose?: ArrayLike<number> }>(
    options: T,
    queue: boolean,
  ): T {
    // A turning agent goes on from its own pose: what is shown is it, its legs and lean the
    // turn's, not a stance to keep.
    if (options.startPose !== undefined || (queue && this.agent.busy) || this.agent.turning)
      return options;
    return { ...options, startPose: this.shownPose() };
  }
}
