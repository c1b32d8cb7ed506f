/**
 * The stepping of the models for a batch of rows, one per agent or request: every row's inputs
 * and recurrent state live in the fused step model's packed `state` rows (agent.json gives the
 * layout), and one step is one onnxruntime call for the whole batch, or the three files in turn
 * (`fused: false`). Views into the rows are made once, so a step allocates nothing of its own
 * (onnxruntime-web makes each call's output tensor: a pre-allocated one is not written to).
 *
 * Per row and step t: the caller writes the objective o_t, the condition c and the noise; run()
 * computes (h, g, z)_t and the Beta's (alpha, beta); carry() then makes the row's outputs and
 * its action a_t the inputs of step t + 1.
 */
import * as ort from 'onnxruntime-web/wasm';
import { ACTION_SIZE, poseFromAction, type ActionCodec } from '../rig/codec.ts';
import { DESCRIPTION_SIZE, createDescriber } from '../rig/description.ts';
import { createPoseBuffers, type PoseBuffers } from '../rig/fk.ts';
import type { Vec } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { BatchRows } from './batchRows.ts';
import { ConditionLayout } from './condition.ts';
import { stepParts } from './manifest.ts';
import type { AgentModels } from './sessions.ts';

/** Each recurrent output and the input it feeds on the next step (named pairs: no string built per step). */
const RECURRENT = [
  ['h', 'h_prev'],
  ['g', 'g_prev'],
  ['z', 'z_prev'],
] as const;

export class ModelStepper {
  readonly condition: ConditionLayout;
  /** The single-state ablation: the posterior reads the real description of the last pose reached. */
  readonly feedsDescription: boolean;
  /** Every row's inputs: the fused step model's packed `state` rows. */
  private readonly state: BatchRows;
  private readonly stepFeeds: Record<string, ort.Tensor>;
  /** What the latest run returned, as `next` rows. */
  private readonly next: BatchRows;
  /** Each part's views by row, looked up once. */
  private readonly objectives: readonly Float32Array[];
  private readonly conditions: readonly Float32Array[];
  private readonly noises: readonly Float32Array[];
  private readonly alphas: readonly Float32Array[];
  private readonly betas: readonly Float32Array[];
  private readonly actionsPrev: readonly Float32Array[];
  private readonly descriptions: readonly Float32Array[] | null;
  /** RECURRENT's pairs as views: [outputs by row, inputs by row]. */
  private readonly recurrent: (readonly [readonly Float32Array[], readonly Float32Array[]])[];
  /** The three models' inputs, one tensor per name, or null where the fused step model runs. */
  private readonly threeFeeds: Record<string, ort.Tensor> | null;
  private readonly portrayalFeeds: Record<string, ort.Tensor> | null;
  private readonly behaviourFeeds: Record<string, ort.Tensor> | null;
  private readonly learnedPose: Float64Array;
  private readonly learnedDescription = new Float64Array(DESCRIPTION_SIZE);
  private readonly fk: PoseBuffers;
  private readonly describe: ReturnType<typeof createDescriber>;

  constructor(
    private readonly models: AgentModels,
    private readonly rig: Rig,
    private readonly codec: ActionCodec,
    readonly rows: number,
    fused = true,
  ) {
    if (models.batch !== null && models.batch !== rows)
      throw new Error(`the models are loaded for batches of ${models.batch}, not ${rows}`);
    const m = models.manifest;
    this.condition = new ConditionLayout(m);
    this.feedsDescription = m.posteriorInput !== 'portrayal';
    const useStep = models.step !== null && fused;
    if (!useStep && models.sessions === null)
      throw new Error(
        'these models were loaded as the fused step model alone: load them with { fused: false } to run the three files',
      );
    const layout = useStep ? m.models.step!.layout : stepParts(m);
    this.state = new BatchRows(rows, layout.state);
    this.stepFeeds = {
      state: new ort.Tensor('float32', this.state.data, [rows, this.state.width]),
    };
    this.next = new BatchRows(rows, layout.next);
    this.objectives = this.state.part('objective');
    this.conditions = this.state.part('condition');
    this.noises = this.state.part('noise');
    this.alphas = this.next.part('alpha');
    this.betas = this.next.part('beta');
    this.actionsPrev = this.state.part('action_prev');
    this.descriptions = this.feedsDescription ? this.state.part('description') : null;
    this.recurrent = RECURRENT.map(
      ([out, prev]) => [this.next.part(out), this.state.part(prev)] as const,
    );
    const tensor = (size: number) =>
      new ort.Tensor('float32', new Float32Array(rows * size), [rows, size]);
    this.threeFeeds = useStep
      ? null
      : {
          ...Object.fromEntries(layout.state.map((p) => [p.name, tensor(p.size)])),
          ...(this.feedsDescription ? {} : { description: tensor(DESCRIPTION_SIZE) }),
          start: tensor(ACTION_SIZE),
        };
    const feedsOf = (names: readonly string[]) =>
      this.threeFeeds && Object.fromEntries(names.map((n) => [n, this.threeFeeds![n]]));
    this.portrayalFeeds = models.sessions && feedsOf(models.sessions.portrayal.inputNames);
    this.behaviourFeeds = models.sessions && feedsOf(models.sessions.behaviour.inputNames);
    this.learnedPose = Float64Array.from(rig.neutral);
    this.fk = createPoseBuffers(rig.joints.length);
    this.describe = createDescriber(rig);
  }

  /** Whether the fused step model runs (one onnxruntime call a step). */
  get fused(): boolean {
    return this.threeFeeds === null;
  }

  /** Row i's objective o_t [OBJECTIVE_SIZE] (a view: write it before run()). */
  objective(i: number): Float32Array {
    return this.objectives[i];
  }

  /** Row i's condition c [C] (a view). */
  conditionRow(i: number): Float32Array {
    return this.conditions[i];
  }

  /** Row i's noise [Z] (a view; zero gives the deterministic portrayal). */
  noise(i: number): Float32Array {
    return this.noises[i];
  }

  /** After run(): row i's Beta parameters [ACTION_SIZE] each (views). */
  alpha(i: number): Float32Array {
    return this.alphas[i];
  }

  beta(i: number): Float32Array {
    return this.betas[i];
  }

  /**
   * Row i at the start of a gesture: h, g, z zero and a_{-1} the start action (ACTION_SIZE
   * numbers of `start` from `at`).
   */
  reset(i: number, start: Vec, at = 0): void {
    for (let r = 0; r < this.recurrent.length; r++) this.recurrent[r][1][i].fill(0);
    this.setAction(i, start, at);
  }

  /** After run(): row i's outputs and its action a_t [ACTION_SIZE] become its inputs for the next step. */
  carry(i: number, action: Vec): void {
    for (let r = 0; r < this.recurrent.length; r++) {
      const [out, prev] = this.recurrent[r];
      prev[i].set(out[i]);
    }
    this.setAction(i, action, 0);
  }

  private setAction(i: number, action: Vec, at: number): void {
    const prev = this.actionsPrev[i];
    for (let k = 0; k < ACTION_SIZE; k++) prev[k] = action[at + k];
    if (!this.descriptions) return;
    // The real description d' of the action's pose, neutral outside the action (as training's FK).
    // (An offset start is a Float32Array already: its copy in `prev` holds the same numbers.)
    poseFromAction(this.rig, this.codec, at === 0 ? action : prev, this.learnedPose);
    this.describe(this.learnedPose, this.learnedDescription, this.fk);
    this.descriptions[i].set(this.learnedDescription);
  }

  /** One step of the models for every row; read the results with alpha() and beta(). */
  async run(): Promise<void> {
    if (!this.threeFeeds) {
      const out = await this.models.step!.run(this.stepFeeds);
      this.next.data.set(out.next.data as Float32Array);
      out.next.dispose();
      return;
    }
    // The three files read one tensor per name: copy each part of the state rows into its own.
    const feeds = this.threeFeeds;
    for (const p of this.state.layout) {
      const dst = feeds[p.name].data as Float32Array;
      for (let i = 0; i < this.rows; i++) dst.set(this.state.row(p.name, i), i * p.size);
    }
    const start = feeds.start.data as Float32Array;
    const at = this.condition.startOffset;
    for (let i = 0; i < this.rows; i++) {
      const c = this.conditions[i];
      for (let k = 0; k < ACTION_SIZE; k++) start[i * ACTION_SIZE + k] = c[at + k];
    }
    const s = this.models.sessions!;
    const take = (t: ort.Tensor, name: string) => {
      const src = t.data as Float32Array;
      const size = src.length / this.rows;
      for (let i = 0; i < this.rows; i++)
        this.next.row(name, i).set(src.subarray(i * size, (i + 1) * size));
      t.dispose();
    };
    if (this.next.has('description')) {
      const out = await s.portrayal.run(this.portrayalFeeds!);
      (feeds.description.data as Float32Array).set(out.description.data as Float32Array);
      take(out.description, 'description');
    }
    const b = await s.behaviour.run(this.behaviourFeeds!);
    const p = await s.animation.run({ h: b.h, g: b.g, z: b.z, start: feeds.start });
    for (const k of ['h', 'g', 'z', 'alpha', 'beta'] as const) take(k in b ? b[k] : p[k], k);
  }
}
