/**
 * The models' side of a pool's step, where they run (in-thread, or in a worker: agent/
 * inferenceServer.ts): the recurrent state, the onnxruntime call, the seeded draws, and the
 * display layers that compose each row's pose and its description. It knows rows, not gestures:
 * the pool (agent/pool.ts) plans each step as a `StepBatch` and applies its `StepOutput`.
 */
import { ACTION_SIZE } from '../rig/codec.ts';
import { DESCRIPTION_SIZE, createDescriber } from '../rig/description.ts';
import { createPoseBuffers } from '../rig/fk.ts';
import { OBJECTIVE_SIZE, type Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { DisplayLayers } from './displayLayers.ts';
import { manifestCodec } from './manifest.ts';
import { ModelStepper } from './modelStepper.ts';
import { Sampler } from './sampling.ts';
import type { AgentModels } from './sessions.ts';
import { restPoseOf } from './startPose.ts';
import {
  GESTURE_PROGRESS,
  GESTURE_ROW,
  copy32,
  copy64,
  createOutput,
  OutputViews,
  readGesture,
  type BatchWriter,
  type StepBatch,
  type StepOutput,
} from './stepBatch.ts';

export interface CoreOptions {
  size: number;
  sampleSeed?: number;
  aimCorrection?: boolean;
  fused?: boolean;
}

/** What a pool steps through: a StepCore here, or one in a worker behind messages. */
export interface StepEngine {
  readonly fused: boolean;
  /** The joints a step may change (the display layers'); the rest hold the stance. */
  readonly movingJoints: Int32Array;
  /** Runs one step of `batch`; resolves with its rows' results (valid until the next run). */
  run(batch: BatchWriter): Promise<StepOutput>;
  /** Row i's state back to the start of a gesture from the action `start` [ACTION_SIZE]. */
  reset(row: number, start: Float32Array): void;
  /** The onnxruntime calls of a step on the current inputs, nothing else updated. */
  inferOnly(): Promise<void>;
  /** Lets the engine's resources go (a worker is terminated). */
  dispose(): void;
}

export class StepCore {
  readonly movingJoints: Int32Array;
  private readonly stepper: ModelStepper;
  private readonly layers: DisplayLayers;
  private readonly sampler: Sampler | null;
  private readonly describe: ReturnType<typeof createDescriber>;
  private readonly scratch;
  /** Each row's stance [J * 4]: where the joints outside the action come from. */
  private readonly stances: Float64Array[];
  /** Each row's latest gesture, reused while it lasts. */
  private readonly gestures: (Gesture | null)[];
  private readonly action = new Float64Array(ACTION_SIZE);
  /** A row's composed pose and its description, before they are copied into the output. */
  private readonly pose: Float64Array;
  private readonly description = new Float64Array(DESCRIPTION_SIZE);
  private readonly poseSize: number;

  constructor(rig: Rig, models: AgentModels, options: CoreOptions) {
    const m = models.manifest;
    const codec = manifestCodec(m, rig);
    this.stepper = new ModelStepper(models, rig, codec, options.size, options.fused !== false);
    this.layers = new DisplayLayers(rig, codec, m, options.aimCorrection === true);
    this.movingJoints = this.layers.movingJoints;
    this.sampler = options.sampleSeed === undefined ? null : new Sampler(options.sampleSeed);
    this.describe = createDescriber(rig);
    this.scratch = createPoseBuffers(rig.joints.length);
    const rest = restPoseOf(m, rig);
    this.poseSize = rest.length;
    this.pose = new Float64Array(rest.length);
    this.stances = Array.from({ length: options.size }, () => Float64Array.from(rest));
    this.gestures = new Array<Gesture | null>(options.size).fill(null);
  }

  get fused(): boolean {
    return this.stepper.fused;
  }

  reset(row: number, start: Float32Array): void {
    this.stepper.reset(row, start);
  }

  inferOnly(): Promise<void> {
    return this.stepper.run();
  }

  /**
   * One step of the batch's rows into `out` (sized for them: createOutput), each row composed in
   * place where `views` of `out` are given. Allocates nothing: the rows are read and written by
   * offset or through views made once.
   */
  async run(b: StepBatch, out: StepOutput, views: OutputViews | null = null): Promise<void> {
    const stepper = this.stepper;
    const p = this.poseSize;
    for (let r = 0; r < b.resetCount; r++) {
      const i = b.rows[b.resets[r]];
      stepper.reset(i, b.starts, r * ACTION_SIZE);
      copy64(this.stances[i], 0, b.stances, r * p, p);
      this.layers.reset(i);
    }
    // A gesture's condition, at its first step: the row keeps it for the steps after.
    const c = stepper.condition.size;
    for (let r = 0; r < b.conditionCount; r++)
      copy32(stepper.conditionRow(b.rows[b.conditioned[r]]), 0, b.conditions, r * c, c);
    for (let k = 0; k < b.count; k++) {
      const i = b.rows[k];
      copy32(stepper.objective(i), 0, b.objectives, k * OBJECTIVE_SIZE, OBJECTIVE_SIZE);
      const noise = stepper.noise(i);
      const z = noise.length;
      if (b.noise) copy32(noise, 0, b.noise, k * z, z);
      // Drawn row after row, then the Betas row after row: one seed gives one sequence.
      else for (let j = 0; j < z; j++) noise[j] = this.sampler ? this.sampler.normal() : 0;
    }
    await stepper.run();
    for (let k = 0; k < b.count; k++) this.applyRow(b, k, out, views);
  }

  /** Row k's action (the Beta's mean, or a draw), its carry, its composed pose and description. */
  private applyRow(b: StepBatch, k: number, out: StepOutput, views: OutputViews | null): void {
    const i = b.rows[k];
    const alpha = this.stepper.alpha(i),
      beta = this.stepper.beta(i);
    const actions = out.actions;
    for (let j = 0; j < ACTION_SIZE; j++) {
      const v = this.sampler
        ? this.sampler.beta(alpha[j], beta[j])
        : alpha[j] / (alpha[j] + beta[j]);
      this.action[j] = v;
      actions[k * ACTION_SIZE + j] = v;
    }
    this.stepper.carry(i, this.action);
    const o = k * GESTURE_ROW;
    const gesture = (this.gestures[i] = readGesture(b.gestures, o, this.gestures[i]));
    const pose = views ? views.poses[k] : this.pose;
    this.layers.compose(
      this.stances[i],
      this.action,
      gesture,
      b.gestures[o + GESTURE_PROGRESS],
      pose,
      i,
    );
    if (views) return void this.describe(pose, views.descriptions[k], this.scratch);
    this.describe(pose, this.description, this.scratch);
    copy64(out.poses, k * this.poseSize, pose, 0, this.poseSize);
    copy64(out.descriptions, k * DESCRIPTION_SIZE, this.description, 0, DESCRIPTION_SIZE);
  }
}

/** The models in this thread: a StepCore, its output written in place step after step. */
export class LocalEngine implements StepEngine {
  private readonly out: StepOutput;
  private readonly views: OutputViews;

  constructor(
    private readonly core: StepCore,
    rows: number,
    poseSize: number,
  ) {
    this.out = createOutput(rows, poseSize);
    this.views = new OutputViews(this.out);
  }

  get fused(): boolean {
    return this.core.fused;
  }

  get movingJoints(): Int32Array {
    return this.core.movingJoints;
  }

  async run(batch: StepBatch): Promise<StepOutput> {
    await this.core.run(batch, this.out, this.views);
    return this.out;
  }

  reset(row: number, start: Float32Array): void {
    this.core.reset(row, start);
  }

  inferOnly(): Promise<void> {
    return this.core.inferOnly();
  }

  dispose(): void {}
}
