/**
 * Steps N agents together, one onnxruntime call per model per frame: the recurrent state
 * (h, g, z and the previous action) of every agent lives in shared batch buffers.
 *
 * Each frame t of a gesture of N frames: o_t = [type, arm, a1, a2, a3, t/N];
 * d_t = portrayal(o_t); (h, g, z)_t = behaviour(o_t, d_t, a_{t-1}, (h, g, z)_{t-1}, noise);
 * (alpha, beta) = animation(h, g, z); a_t = alpha / (alpha + beta), or a seeded Beta draw.
 */
import * as ort from 'onnxruntime-web';
import { createCodec, poseFromAction, type ActionCodec } from '../rig/codec.ts';
import { createDescriber, describeLocalPose } from '../rig/description.ts';
import { createPoseBuffers } from '../rig/fk.ts';
import { gestureHead, pointDirection, type Arm, type Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { encodeAction } from '../rig/codec.ts';
import { loadModels, type AgentModels, type ModelReader } from './sessions.ts';
import { Sampler } from './sampling.ts';
import { AimCorrector } from './aimCorrection.ts';
import { GazeLayer } from './gaze.ts';
import { applyHandShape, handShapeWeight, parseHandShapes, type HandShapes } from './handShape.ts';
import { BatchRows } from './batchRows.ts';
import { stepParts } from './manifest.ts';

export interface PointOptions {
  target: ArrayLike<number>;
  /** Defaults to the side the target is on (the character's left is +X). */
  arm?: Arm;
  frames?: number;
}

export interface WaveOptions {
  arm: Arm;
  exaggeration: number;
  frames?: number;
}

export interface GestureEnd {
  gesture: Gesture;
  frames: number;
  interrupted: boolean;
}

export interface PoolOptions {
  /** Number of agents stepped together. */
  size?: number;
  /** Draw z noise and Beta samples from this seed; without it the agent is deterministic (means). */
  sampleSeed?: number;
  /**
   * Turn a pointing arm the last few degrees onto its target (agent/aimCorrection.ts). Off by
   * default, so poses and metrics are the models' own; the demo turns it on.
   */
  aimCorrection?: boolean;
  /** Use the fused step model where the manifest has one (default); false runs the three files. */
  fused?: boolean;
}

interface Active {
  gesture: Gesture;
  head: Float64Array;
  t: number;
  frames: number;
}

/** One agent of a pool: its current gesture, its pose, and its events. */
export class GestureAgent {
  /** Local rotations [J * 4] of the canonical rig: the pose after the latest step. */
  readonly pose: Float64Array;
  /** The real description d' [42] of that pose. */
  readonly description = new Float64Array(42);
  active: Active | null = null;
  private queue: Active[] = [];
  private listeners: ((e: GestureEnd) => void)[] = [];

  constructor(
    private readonly pool: AgentPool,
    readonly index: number,
  ) {
    this.pose = Float64Array.from(pool.rig.neutral);
    describeLocalPose(pool.rig, this.pose, this.description);
  }

  /** Points at a target (root frame, metres). Interrupts the current gesture unless queued. */
  point(options: PointOptions, queue = false): Gesture {
    const t = options.target;
    if (!t || t.length !== 3 || !Array.from(t).every(Number.isFinite))
      throw new Error(
        `point: target must be three finite numbers, not ${JSON.stringify(Array.from(t ?? []))}`,
      );
    const rig = this.pool.rig;
    const arm = options.arm ?? (t[0] >= 0 ? 'left' : 'right');
    const dir = pointDirection(rig, t, arm);
    if (dir[2] < -0.35)
      throw new Error(
        'point: the target is behind the character; turn the character to face it first',
      );
    return this.start(
      { type: 'point', target: Array.from(t), arm },
      options.frames ?? this.pool.defaultFrames.point,
      queue,
    );
  }

  wave(options: WaveOptions, queue = false): Gesture {
    return this.start(
      { type: 'wave', arm: options.arm, exaggeration: options.exaggeration },
      options.frames ?? this.pool.defaultFrames.wave,
      queue,
    );
  }

  /** Called with each gesture that ends or is interrupted. Returns a function that unsubscribes. */
  onEnd(listener: (e: GestureEnd) => void): () => void {
    this.listeners.push(listener);
    return () => (this.listeners = this.listeners.filter((l) => l !== listener));
  }

  /** Stops the current gesture and clears the queue; the pose stays where it is. */
  stop(): void {
    if (this.active) this.emit(this.active, true);
    this.active = null;
    this.queue = [];
  }

  get busy(): boolean {
    return this.active !== null;
  }

  private start(gesture: Gesture, frames: number, queue: boolean): Gesture {
    if (!Number.isInteger(frames) || frames < 2 || frames > 3000)
      throw new Error(`frames must be an integer from 2 to 3000, not ${frames}`);
    const next: Active = { gesture, head: gestureHead(this.pool.rig, gesture), t: 0, frames };
    if (queue && this.active) {
      this.queue.push(next);
      return gesture;
    }
    if (this.active) {
      // Interruption: keep the recurrent state, so the new gesture continues from this pose.
      this.emit(this.active, true);
    } else {
      this.pool.resetState(this.index);
    }
    this.active = next;
    return gesture;
  }

  /** @internal after a step: ends a finished gesture (with its event) and starts the next queued one. */
  advance(): void {
    const a = this.active;
    if (!a) return;
    if (a.t >= a.frames) {
      this.emit(a, false);
      this.active = this.queue.shift() ?? null;
    }
  }

  private emit(a: Active, interrupted: boolean): void {
    const e = { gesture: a.gesture, frames: a.t, interrupted };
    for (const l of this.listeners) l(e);
  }
}

/** Each recurrent output and the input it feeds on the next step (named pairs: no string built per frame). */
const RECURRENT = [
  ['h', 'h_prev'],
  ['g', 'g_prev'],
  ['z', 'z_prev'],
] as const;

export class AgentPool {
  readonly agents: GestureAgent[];
  readonly codec: ActionCodec;
  readonly defaultFrames: { point: number; wave: number };
  private readonly n: number;
  /** Every agent's recurrent state and inputs: the fused step model's packed `state` rows. */
  private readonly state: BatchRows;
  private readonly stateTensor: ort.Tensor;
  /** What the latest step returned, as `next` rows (each call's output is copied into it). */
  private readonly next: BatchRows;
  /** The three models' inputs, one tensor per name, or null where the fused step model runs. */
  private readonly threeFeeds: Record<string, ort.Tensor> | null;
  /** The latest actions [N * 45]. */
  private readonly actions: Float32Array;
  private readonly neutralAction: Float32Array;
  private readonly neutralDescription: Float32Array;
  private readonly action = new Float64Array(45);
  private readonly scratch;
  private readonly describe: ReturnType<typeof createDescriber>;
  private readonly sampler: Sampler | null;
  private readonly handShapes: HandShapes | null;
  private readonly aim: AimCorrector | null;
  private readonly gaze: GazeLayer;
  /** The learned pose's description, which a single-state agent feeds back. */
  private readonly learned = new Float64Array(42);

  private constructor(
    readonly rig: Rig,
    readonly models: AgentModels,
    options: PoolOptions,
  ) {
    const m = models.manifest;
    this.n = options.size ?? 1; // checked by load()
    this.codec = createCodec(
      Int32Array.from(m.codec.joints, (j) => rig.index(j)),
      m.codec.neutral.flat(),
      m.codec.ranges.flat(),
    );
    const fused = models.step && options.fused !== false;
    const layout = fused ? m.models.step!.layout : stepParts(m);
    this.state = new BatchRows(this.n, layout.state);
    this.stateTensor = new ort.Tensor('float32', this.state.data, [this.n, this.state.width]);
    this.next = new BatchRows(this.n, layout.next);
    this.threeFeeds = fused
      ? null
      : Object.fromEntries(
          [
            ...layout.state,
            ...(this.state.has('description') ? [] : [{ name: 'description', size: 42 }]),
          ].map((p) => [
            p.name,
            new ort.Tensor('float32', new Float32Array(this.n * p.size), [this.n, p.size]),
          ]),
        );
    this.actions = new Float32Array(this.n * 45);
    const neutralAction = encodeAction(this.codec, this.codec.neutral);
    this.neutralAction = Float32Array.from(neutralAction);
    this.neutralDescription = Float32Array.from(describeLocalPose(rig, rig.neutral));
    this.scratch = createPoseBuffers(rig.joints.length);
    this.describe = createDescriber(rig);
    this.sampler = options.sampleSeed === undefined ? null : new Sampler(options.sampleSeed);
    this.handShapes = m.handShapes ? parseHandShapes(rig, m.handShapes) : null;
    this.aim = options.aimCorrection ? new AimCorrector(rig) : null;
    this.gaze = new GazeLayer(rig);
    const mean = m.training.meanFrames ?? {};
    this.defaultFrames = {
      point: Math.round(mean.point ?? 75),
      wave: Math.round(mean.wave ?? 100),
    };
    this.agents = Array.from({ length: this.n }, (_, i) => new GestureAgent(this, i));
    for (let i = 0; i < this.n; i++) this.resetState(i);
  }

  static async load(read: ModelReader, rig: Rig, options: PoolOptions = {}): Promise<AgentPool> {
    const size = options.size ?? 1;
    if (!Number.isInteger(size) || size < 1)
      throw new Error(`pool size must be a positive integer, not ${options.size}`);
    return new AgentPool(rig, await loadModels(read, rig, size), options);
  }

  get manifest() {
    return this.models.manifest;
  }

  /** @internal the recurrent state of agent i back to the start of a gesture from rest. */
  resetState(i: number): void {
    for (const [, prev] of RECURRENT) this.state.row(prev, i).fill(0);
    this.state.row('action_prev', i).set(this.neutralAction);
    if (this.state.has('description'))
      this.state.row('description', i).set(this.neutralDescription);
  }

  /** Advances every busy agent by one frame. Resolves once poses and events are updated. */
  async step(): Promise<void> {
    const busy = this.agents.filter((a) => a.active);
    if (busy.length === 0) return;
    for (const agent of busy) {
      const a = agent.active!;
      a.t += 1;
      const objective = this.state.row('objective', agent.index);
      for (let k = 0; k < 5; k++) objective[k] = a.head[k];
      objective[5] = a.t / a.frames;
    }
    if (this.sampler)
      for (let i = 0; i < this.n; i++) {
        const noise = this.state.row('noise', i);
        for (let k = 0; k < noise.length; k++) noise[k] = this.sampler.normal();
      }
    await this.runModels(busy);
    for (const agent of busy) agent.advance();
  }

  /**
   * The low-level step: runs the models on the given objectives [N * 6] (and noise [N * Z]; zero
   * when omitted) for every agent of the pool, advancing their recurrent state and poses.
   * Returns the actions [N * 45]. For replaying recorded objectives and for tests.
   */
  async stepObjectives(
    objectives: ArrayLike<number>,
    noise?: ArrayLike<number>,
  ): Promise<Float32Array> {
    if (objectives.length !== this.n * 6)
      throw new Error(
        `stepObjectives: expected ${this.n * 6} objective numbers, got ${objectives.length}`,
      );
    const z = this.manifest.sizes.z;
    if (noise && noise.length !== this.n * z)
      throw new Error(`stepObjectives: expected ${this.n * z} noise numbers, got ${noise.length}`);
    for (let i = 0; i < this.n; i++) {
      const objective = this.state.row('objective', i);
      for (let k = 0; k < 6; k++) objective[k] = objectives[i * 6 + k];
      const row = this.state.row('noise', i);
      for (let k = 0; k < z; k++) row[k] = noise ? noise[i * z + k] : 0;
    }
    await this.runModels(this.agents);
    return this.actions;
  }

  /**
   * @internal for the benchmark: the onnxruntime calls of one step on the current inputs, with
   * no state, pose or event updated (what the models cost, apart from the JavaScript around them).
   */
  async inferOnly(): Promise<void> {
    await this.infer();
  }

  /** The `next` rows for the batch: one fused call, or the three models in turn. */
  private async infer(): Promise<BatchRows> {
    if (!this.threeFeeds) {
      const out = await this.models.step!.run({ state: this.stateTensor });
      this.next.data.set(out.next.data as Float32Array);
      out.next.dispose();
      return this.next;
    }
    // The three files read one tensor per name: copy each part of the state rows into its own.
    const feeds = this.threeFeeds;
    for (const p of this.state.layout) {
      const dst = feeds[p.name].data as Float32Array;
      for (let i = 0; i < this.n; i++) dst.set(this.state.row(p.name, i), i * p.size);
    }
    const s = this.models.sessions;
    const next = this.next;
    const take = (t: ort.Tensor, name: string) => {
      const src = t.data as Float32Array;
      const size = src.length / this.n;
      for (let i = 0; i < this.n; i++)
        next.row(name, i).set(src.subarray(i * size, (i + 1) * size));
      t.dispose();
    };
    if (next.has('description')) {
      const out = await s.portrayal.run({ objective: feeds.objective });
      (feeds.description.data as Float32Array).set(out.description.data as Float32Array);
      take(out.description, 'description');
    }
    const b = await s.behaviour.run(feeds);
    const p = await s.animation.run({ h: b.h, g: b.g, z: b.z });
    for (const k of ['h', 'g', 'z', 'alpha', 'beta'] as const) take(k in b ? b[k] : p[k], k);
    return next;
  }

  private async runModels(agents: GestureAgent[]): Promise<void> {
    const next = await this.infer();
    const portrayal = this.manifest.posteriorInput === 'portrayal';
    for (const agent of agents) {
      const i = agent.index;
      for (const [out, prev] of RECURRENT) this.state.row(prev, i).set(next.row(out, i));
      const alpha = next.row('alpha', i),
        betaP = next.row('beta', i),
        actionPrev = this.state.row('action_prev', i);
      for (let k = 0; k < 45; k++) {
        const v = this.sampler
          ? this.sampler.beta(alpha[k], betaP[k])
          : alpha[k] / (alpha[k] + betaP[k]);
        this.action[k] = v;
        actionPrev[k] = v;
        this.actions[i * 45 + k] = v;
      }
      poseFromAction(this.rig, this.codec, this.action, agent.pose);
      this.describe(agent.pose, this.learned, this.scratch);
      if (!portrayal) this.state.row('description', i).set(this.learned);
      // Presentation layers, which the models never see: the eyes and fingers (outside the
      // action) and the optional aim correction.
      const a = agent.active;
      if (a) {
        const progress = a.t / a.frames;
        const target = a.gesture.type === 'point' ? a.gesture.target : null;
        this.gaze.apply(agent.pose, this.scratch, target, handShapeWeight(progress));
        if (this.handShapes)
          applyHandShape(
            this.handShapes,
            this.rig,
            a.gesture.type,
            a.gesture.arm,
            progress,
            agent.pose,
          );
        if (this.aim && target) this.aim.apply(agent.pose, a.gesture.arm, target);
        this.describe(agent.pose, agent.description, this.scratch);
      } else agent.description.set(this.learned);
    }
  }
}
