/**
 * Steps N agents together, one onnxruntime call per step for the whole pool (agent/modelStepper.ts).
 *
 * Each step t of a gesture of N frames reads x_t = [o_t, c]: the objective o_t = [type, arm, a1,
 * a2, a3, t/N] and the gesture's condition c = [style, start, cues] (docs/contract.md section 3),
 * and returns a_t = alpha / (alpha + beta), or a seeded Beta draw. The agents step at the models'
 * 30 Hz: `update(seconds)` runs the steps a display's time owes, and each agent's `displayPose`
 * interpolates between its last two stepped poses.
 */
import { ACTION_SIZE, type ActionCodec } from '../rig/codec.ts';
import { DESCRIPTION_SIZE } from '../rig/description.ts';
import type { Rig } from '../rig/rig.ts';
import { ConditionLayout } from './condition.ts';
import { GestureAgent, type AgentHost } from './gestureAgent.ts';
import { defaultFrames, manifestCodec, type AgentManifest } from './manifest.ts';
import { loadModels, type AgentModels, type ModelReader } from './sessions.ts';
import { restPoseOf, startAction } from './startPose.ts';
import { BatchWriter, OutputViews, copy32, copy64, type StepOutput } from './stepBatch.ts';
import { LocalEngine, StepCore, type StepEngine } from './stepCore.ts';
import { StepClock } from './stepClock.ts';
import { StyleTable, type StyleEntry, type StyleListing } from './styles.ts';
import { loadWorkerEngine } from './workerEngine.ts';

export type { GestureEnd, PointOptions, WaveOptions } from './gestureAgent.ts';
export { GestureAgent } from './gestureAgent.ts';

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
  /** The most steps one update() runs (default 8, a frame of up to 267 ms); time owed beyond them is dropped. */
  maxStepsPerUpdate?: number;
  /**
   * Run the models (their state, onnxruntime, the display layers) in a Web Worker (in Node, a
   * worker thread), so that a step costs this thread only its planning and a copy of the poses.
   */
  worker?: boolean;
}

export class AgentPool implements AgentHost {
  readonly agents: GestureAgent[];
  readonly codec: ActionCodec;
  readonly defaultFrames: { point: number; wave: number };
  readonly styleTable: StyleTable;
  readonly conditionLayout: ConditionLayout;
  /** The manifest's rest pose [J * 4], where every agent begins. */
  readonly restPose: Float64Array;
  readonly movingJoints: Int32Array;
  readonly aimCorrection: boolean;
  private readonly clock: StepClock;
  private readonly n: number;
  /** The latest actions [N * ACTION_SIZE]. */
  private readonly actions: Float32Array;
  private readonly start = new Float32Array(ACTION_SIZE);
  private readonly batch: BatchWriter;
  /** The agents the step in progress runs (reused: a step allocates no list). */
  private readonly stepping: GestureAgent[] = [];
  private stepListeners: ((stepped: readonly GestureAgent[]) => void)[] = [];
  private updating: Promise<number> | null = null;
  /** One step at a time: the rows and the list of agents stepped are shared. */
  private inFlight = false;
  /** The engine's last output, and views of its rows where it is the same from step to step. */
  private lastOut: StepOutput | null = null;
  private outViews: OutputViews | null = null;
  /** stepObjectives wrote conditions of the caller's into the models' rows. */
  private conditionsGiven = false;
  /**
   * @internal for the benchmark: milliseconds of this thread spent in steps (planning, the
   * engine's synchronous part, applying the results, interpolating); in-thread the models'
   * work may fall outside it, so time the whole update there.
   */
  mainThreadMs = 0;

  private constructor(
    readonly rig: Rig,
    readonly manifest: AgentManifest,
    private readonly engine: StepEngine,
    private readonly localModels: AgentModels | null,
    options: PoolOptions,
  ) {
    const m = manifest;
    this.n = options.size ?? 1; // checked by load()
    this.codec = manifestCodec(m, rig);
    this.styleTable = new StyleTable(m.sizes.style, m.styles, m.defaultStyles);
    this.conditionLayout = new ConditionLayout(m);
    this.restPose = restPoseOf(m, rig);
    this.movingJoints = engine.movingJoints;
    this.aimCorrection = options.aimCorrection === true;
    this.clock = new StepClock(1 / m.fps, options.maxStepsPerUpdate ?? 8);
    this.actions = new Float32Array(this.n * ACTION_SIZE);
    this.batch = new BatchWriter(this.n, this.conditionLayout.size, this.restPose.length);
    this.defaultFrames = defaultFrames(m);
    this.agents = Array.from(
      { length: this.n },
      (_, i) => new GestureAgent(this, i, this.restPose),
    );
    for (let i = 0; i < this.n; i++) this.resetState(i);
  }

  static async load(read: ModelReader, rig: Rig, options: PoolOptions = {}): Promise<AgentPool> {
    const size = options.size ?? 1;
    if (!Number.isInteger(size) || size < 1)
      throw new Error(`pool size must be a positive integer, not ${options.size}`);
    const core = { ...options, size };
    if (options.worker === true) {
      const { engine, manifest } = await loadWorkerEngine(read, rig, core);
      return new AgentPool(rig, manifest, engine, null, options);
    }
    const models = await loadModels(read, rig, { batch: size, fused: options.fused !== false });
    const engine = new LocalEngine(new StepCore(rig, models, core), size, rig.joints.length * 4);
    return new AgentPool(rig, models.manifest, engine, models, options);
  }

  /** @internal a pool on an engine of the caller's (tests run the worker's side in Node so). */
  static fromEngine(
    rig: Rig,
    manifest: AgentManifest,
    engine: StepEngine,
    options: PoolOptions = {},
  ): AgentPool {
    return new AgentPool(rig, manifest, engine, null, options);
  }

  /**
   * The pool's loaded models, for portrayBatch and fitStyle. A pool loaded with `worker: true`
   * runs them in its worker and has none here: load a set with loadModels.
   */
  get models(): AgentModels {
    if (!this.localModels)
      throw new Error(
        'pool.models: a pool loaded with { worker: true } runs its models in the worker; load a set here with loadModels',
      );
    return this.localModels;
  }

  /**
   * The styles to offer: agent.json's (less those that move like another; a gesture may still
   * name them), then those added; each with its label.
   */
  get styles(): StyleListing[] {
    return this.styleTable.list();
  }

  /** Adds a style (a fitted one, say: agent/fitStyle.ts) for gestures of its type to name. */
  addStyle(style: StyleEntry): void {
    this.styleTable.add(style);
  }

  /** Steps dropped by update() because a display stalled for more than its cap of steps. */
  get droppedSteps(): number {
    return this.clock.dropped;
  }

  /** Whether the fused step model runs (one onnxruntime call a step). */
  get fused(): boolean {
    return this.engine.fused;
  }

  /** Lets the models go: a pool loaded with `worker: true` terminates its worker. */
  dispose(): void {
    this.engine.dispose();
  }

  /**
   * The models' recurrent state of agent i back to the start of a gesture from `start` (an
   * action [ACTION_SIZE], clamped to [0, 1]; the encoding of the agent's pose when omitted). Gestures do
   * this themselves; it is for replaying recorded steps with stepObjectives.
   */
  resetState(i: number, start?: ArrayLike<number>): void {
    if (start === undefined) startAction(this.codec, this.agents[i].pose, this.start);
    else {
      if (start.length !== ACTION_SIZE)
        throw new Error(
          `resetState: a start action has ${ACTION_SIZE} numbers, not ${start.length}`,
        );
      for (let k = 0; k < ACTION_SIZE; k++) this.start[k] = Math.min(1, Math.max(0, start[k]));
    }
    this.engine.reset(i, this.start);
  }

  /** Called after every step with the agents it stepped, before their gestures' end events. */
  onStep(listener: (stepped: readonly GestureAgent[]) => void): () => void {
    this.stepListeners.push(listener);
    return () => (this.stepListeners = this.stepListeners.filter((l) => l !== listener));
  }

  /**
   * Advances the display clock by `deltaSeconds` and runs the steps it owes at the models' rate
   * (1 / fps each), at most `maxStepsPerUpdate`; then sets each agent's displayPose between its
   * last two stepped poses. Resolves with the number of steps run. Safe to call again while a
   * call is in flight: the time is added and the running call takes the steps. Never throws in
   * a render loop: a zero or negative delta (a first animation frame can be stamped before the
   * time taken just before it) counts as 0, and so does a non-finite one, with a warning once.
   */
  update(deltaSeconds: number): Promise<number> {
    this.clock.advance(this.displayDelta(deltaSeconds));
    if (!this.updating) this.updating = this.runOwedSteps().finally(() => (this.updating = null));
    return this.updating;
  }

  private warnedDelta = false;

  private displayDelta(seconds: number): number {
    if (typeof seconds === 'number' && Number.isFinite(seconds)) return Math.max(0, seconds);
    if (!this.warnedDelta) {
      this.warnedDelta = true;
      console.warn(
        `rlanimate: AgentPool.update() takes the seconds since the last update; ${String(seconds)} was taken as 0 (warned once)`,
      );
    }
    return 0;
  }

  private async runOwedSteps(): Promise<number> {
    let steps = 0;
    while (this.clock.take()) {
      await this.stepOnce();
      steps++;
    }
    const t = performance.now();
    const f = this.clock.fraction;
    for (const agent of this.agents) agent.interpolate(f);
    this.mainThreadMs += performance.now() - t;
    return steps;
  }

  /**
   * Advances every busy agent by one step, whatever the time (update() keeps the models' rate).
   * Resolves once poses and events are updated; displayPose is then the stepped pose.
   */
  async step(): Promise<void> {
    await this.stepOnce();
    for (const agent of this.agents) agent.interpolate(1);
  }

  private async stepOnce(): Promise<void> {
    if (this.inFlight)
      throw new Error('a step is in flight: await it (update() may be called at any time)');
    this.inFlight = true;
    try {
      await this.stepBusyAgents();
    } finally {
      this.inFlight = false;
    }
  }

  private async stepBusyAgents(): Promise<void> {
    let t = performance.now();
    const stepping = this.stepping;
    let count = 0;
    for (let i = 0; i < this.agents.length; i++) {
      const agent = this.agents[i];
      agent.beginStep();
      // An agent turning before a point holds its pose: the models start once it faces the
      // target. One holding a point shows its hold without them (agent/holdPose.ts).
      if (agent.active && !agent.turnStep() && !agent.holdStep()) stepping[count++] = agent;
    }
    // Written in place and trimmed to its count (emptying it would give up its storage).
    stepping.length = count;
    if (stepping.length === 0) return void (this.mainThreadMs += performance.now() - t);
    const batch = this.batch;
    batch.clear();
    for (let s = 0; s < stepping.length; s++) {
      const agent = stepping[s];
      const start = agent.takeStart();
      const a = agent.active!;
      agent.progressStep(); // a moving target read, the progress advanced
      const k = batch.add(agent.index, a.gesture, a.t, a.frames, a.head);
      // The gesture's first step: its start, and its condition (written once, kept by the
      // models' side); every row's condition again after stepObjectives gave others.
      if (start) batch.reset(k, start, agent.stance);
      if (start || this.conditionsGiven) batch.condition(k, agent.condition);
    }
    this.conditionsGiven = false;
    // The engine's own part of the call (in a worker, posting the plan) is the page's too.
    const running = this.engine.run(batch);
    this.mainThreadMs += performance.now() - t;
    const out = await running;
    t = performance.now();
    this.applyOutput(stepping, out);
    for (const agent of stepping) agent.finishStep();
    for (const l of this.stepListeners) l(stepping);
    for (const agent of stepping) agent.advance();
    this.mainThreadMs += performance.now() - t;
  }

  /**
   * The low-level step: runs the models for every agent of the pool on the given objectives
   * [N * 6], noise [N * Z] (zero when omitted) and conditions [N * C] (each agent's own when
   * omitted), advancing their recurrent state and poses but not their gestures. Returns the
   * actions [N * ACTION_SIZE]. For replaying recorded steps (after resetState) and for tests.
   */
  async stepObjectives(
    objectives: ArrayLike<number>,
    noise?: ArrayLike<number>,
    conditions?: ArrayLike<number>,
  ): Promise<Float32Array> {
    if (this.inFlight)
      throw new Error('a step is in flight: await it before stepping recorded objectives');
    const { z, condition: c } = this.manifest.sizes;
    for (const [name, given, width] of [
      ['objective', objectives, 6],
      ['noise', noise, z],
      ['condition', conditions, c],
    ] as const)
      if (given && given.length !== this.n * width)
        throw new Error(
          `stepObjectives: expected ${this.n * width} ${name} numbers, got ${given.length}`,
        );
    const batch = this.batch;
    batch.clear(Float32Array.from(noise ?? new Float32Array(this.n * z)));
    for (const agent of this.agents) {
      const i = agent.index;
      const a = agent.active;
      const k = batch.add(
        i,
        a ? a.gesture : null,
        a ? a.t : 0,
        a ? a.frames : 1,
        null,
        objectives,
        i * 6,
      );
      if (conditions) batch.condition(k, conditions, i * c);
      else batch.condition(k, agent.condition);
      this.conditionsGiven ||= conditions !== undefined;
      agent.beginStep();
    }
    this.inFlight = true;
    let out: StepOutput;
    try {
      out = await this.engine.run(batch);
    } finally {
      this.inFlight = false;
    }
    this.applyOutput(this.agents, out);
    for (const agent of this.agents) agent.interpolate(1);
    return this.actions;
  }

  /**
   * @internal for the benchmark: the onnxruntime calls of one step on the current inputs, with
   * no state, pose or event updated (what the models cost, apart from the JavaScript around them).
   */
  async inferOnly(): Promise<void> {
    await this.engine.inferOnly();
  }

  /** After a run: each stepped agent's action, and its pose and description where it takes them. */
  private applyOutput(stepped: readonly GestureAgent[], out: StepOutput): void {
    // An output that lasts (the in-thread engine's, the same every step) is copied out of
    // through views of its rows made once; a worker's, new at each step, by offset.
    if (out !== this.outViews?.out)
      this.outViews = out === this.lastOut ? new OutputViews(out) : null;
    this.lastOut = out;
    const views = this.outViews;
    const p = this.restPose.length;
    for (let k = 0; k < stepped.length; k++) {
      const agent = stepped[k];
      const i = agent.index;
      if (views) this.actions.set(views.actions[k], i * ACTION_SIZE);
      else copy32(this.actions, i * ACTION_SIZE, out.actions, k * ACTION_SIZE, ACTION_SIZE);
      if (!agent.takesStep) continue;
      if (views) {
        agent.pose.set(views.poses[k]);
        agent.description.set(views.descriptions[k]);
      } else {
        copy64(agent.pose, 0, out.poses, k * p, p);
        copy64(agent.description, 0, out.descriptions, k * DESCRIPTION_SIZE, DESCRIPTION_SIZE);
      }
    }
  }
}
