/**
 * The pose a binding shows, from an action: the start pose's rotations outside the action, the
 * decoded action joints, then the presentation layers the models never see: a point's head turn
 * toward its target, the eyes (gaze), the gesturing hand's fingers (hand shape) and, optionally,
 * the last degrees of a point (aim correction). The agent pool and the batch portrayer both show
 * poses through this.
 */
import { setActionJoints, type ActionCodec } from '../rig/codec.ts';
import { createPoseBuffers, fkClosure, fkJoints, type PoseBuffers } from '../rig/fk.ts';
import type { Gesture } from '../rig/objective.ts';
import type { Vec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { AimCorrector } from './aimCorrection.ts';
import { GazeLayer } from './gaze.ts';
import { HeadTurn } from './headTurn.ts';
import { applyHandShape, handShapeWeight, parseHandShapes, type HandShapes } from './handShape.ts';
import type { AgentManifest } from './manifest.ts';

export class DisplayLayers {
  private readonly gaze: GazeLayer;
  private readonly headTurn: HeadTurn;
  private readonly handShapes: HandShapes | null;
  private readonly aim: AimCorrector | null;
  private readonly fk: PoseBuffers;
  /** The joints the head turn and the gaze read (the eyes, the head and their ancestors): FK visits these alone. */
  private readonly headChain: Int32Array;

  constructor(
    private readonly rig: Rig,
    private readonly codec: ActionCodec,
    manifest: AgentManifest,
    aimCorrection: boolean,
  ) {
    this.gaze = new GazeLayer(rig);
    this.headTurn = new HeadTurn(rig);
    this.handShapes = manifest.handShapes ? parseHandShapes(rig, manifest.handShapes) : null;
    this.aim = aimCorrection ? new AimCorrector(rig) : null;
    this.fk = createPoseBuffers(rig.joints.length);
    this.headChain = fkClosure(rig.parents, [
      ...Array.from(rig.effectorJoints).filter((j) => /Eye$/.test(rig.joints[j])),
      rig.index('Head'),
    ]);
    const moving = new Set<number>(codec.joints);
    for (const j of rig.effectorJoints) if (/Eye$/.test(rig.joints[j])) moving.add(j);
    if (this.handShapes)
      for (const arm of ['left', 'right'] as const)
        for (const j of this.handShapes.joints[arm]) moving.add(j);
    this.movingJoints = Int32Array.from([...moving].sort((a, b) => a - b));
  }

  /** Row `row` begins again (a new agent or start pose): it shows no correction carried over. */
  reset(row: number): void {
    this.aim?.reset(row);
  }

  /** The joints compose() may set: every other joint holds the stance's rotation. */
  readonly movingJoints: Int32Array;

  /**
   * out = `stance` with the action's joints, and the layers of `gesture` at progress p = t/N
   * (none where gesture is null), for row `row` of the caller's rows (the aim correction eases
   * over a row's steps). Allocates nothing.
   */
  compose(
    stance: Float64Array,
    action: Vec,
    gesture: Gesture | null,
    progress: number,
    out: Float64Array,
    row = 0,
  ): void {
    out.set(stance);
    setActionJoints(this.codec, action, out);
    if (!gesture) {
      this.aim?.follow(out, null, null, progress, row);
      return;
    }
    const target = gesture.type === 'point' ? gesture.target : null;
    const weight = handShapeWeight(progress);
    if (target && weight > 0) {
      this.headTurn.apply(out, this.headFk(out), target, weight);
    }
    // The eyes from the head as turned.
    this.gaze.apply(out, this.headFk(out), target, weight);
    if (this.handShapes) applyHandShape(this.handShapes, gesture.type, gesture.arm, progress, out);
    this.aim?.follow(out, gesture.arm, target, progress, row);
  }

  private headFk(pose: Float64Array): PoseBuffers {
    return fkJoints(this.fk, pose, this.rig.offsets, this.rig.parents, this.headChain);
  }
}
