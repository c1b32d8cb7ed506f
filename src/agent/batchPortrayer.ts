/**
 * Portrays many gestures at once: each request (a gesture, its length, a style vector and the
 * pose it starts from) is one row of a batch of the step model, stepped together until the
 * longest ends, with the poses shown as the runtime shows them (agent/displayLayers.ts): for the
 * command line's generate and eval. portrayPositions gives the metric joints alone, for fitting
 * styles (agent/fitStyle.ts). Deterministic: zero noise and the Beta's mean.
 */
import { ACTION_SIZE, setActionJoints, type ActionCodec } from '../rig/codec.ts';
import { gestureCues } from '../rig/cues.ts';
import { fkClosure, fkJoints, createPoseBuffers } from '../rig/fk.ts';
import { gestureHead, type Gesture } from '../rig/objective.ts';
import type { PositionSequence, TipSequence } from '../metrics/sequence.ts';
import type { Rig } from '../rig/rig.ts';
import { DisplayLayers } from './displayLayers.ts';
import { manifestCodec } from './manifest.ts';
import { ModelStepper } from './modelStepper.ts';
import type { AgentModels } from './sessions.ts';
import { checkStartPose, restPoseOf, startAction } from './startPose.ts';

export interface PortrayalRequest {
  gesture: Gesture;
  frames: number;
  /** The style vector (sizes.style numbers): a manifest style's, or a fitted one. */
  style: ArrayLike<number>;
  /** The local pose [J * 4] it starts from; the manifest's restPose when omitted. */
  startPose?: ArrayLike<number>;
}

export interface Portrayal {
  /** Local poses [J * 4] per frame, hand shape and gaze applied; empty with `poses: false`. */
  poses: Float64Array[];
  /** The ten metric joints per frame, [frames * 30] (root frame, metres). */
  positions: PositionSequence;
  /** The index fingertips (HandIndex4) per frame, left then right, [frames * 6] (root frame). */
  tips: TipSequence;
}

export interface PortrayOptions {
  /** Keep every frame's pose (default true); false keeps only positions and fingertips. */
  poses?: boolean;
  /** Apply the aim correction to points (default false: the models' own pointing). */
  aimCorrection?: boolean;
  /**
   * Use the fused step model where the models have it (default); false runs the three files,
   * which needs models loaded with `fused: false`.
   */
  fused?: boolean;
}

interface Row {
  request: PortrayalRequest;
  head: Float64Array;
  stance: Float64Array;
  poses: Float64Array[];
  positions: PositionSequence;
  tips: TipSequence | null;
}

/**
 * Portrays every request, in batches of the models' fixed batch size (all at once where the
 * models take any batch). Bad requests are refused, by index, before anything runs. The
 * sessions must not be stepping elsewhere (a pool on the same models) meanwhile.
 */
export async function portrayBatch(
  models: AgentModels,
  rig: Rig,
  requests: readonly PortrayalRequest[],
  options: PortrayOptions = {},
): Promise<Portrayal[]> {
  const rows = await runRequests(models, rig, requests, {
    display: true,
    keepPoses: options.poses !== false,
    aimCorrection: !!options.aimCorrection,
    fused: options.fused !== false,
  });
  return rows.map((r) => ({ poses: r.poses, positions: r.positions, tips: r.tips! }));
}

/**
 * The ten metric joints per frame of each request's portrayal, and nothing else: they are the
 * action's joints, so no display layer runs (what a fit, which scores many candidates, needs).
 */
export async function portrayPositions(
  models: AgentModels,
  rig: Rig,
  requests: readonly PortrayalRequest[],
): Promise<PositionSequence[]> {
  const rows = await runRequests(models, rig, requests, {
    display: false,
    keepPoses: false,
    aimCorrection: false,
    fused: true,
  });
  return rows.map((r) => r.positions);
}

interface RunOptions {
  display: boolean;
  keepPoses: boolean;
  aimCorrection: boolean;
  fused: boolean;
}

async function runRequests(
  models: AgentModels,
  rig: Rig,
  requests: readonly PortrayalRequest[],
  options: RunOptions,
): Promise<Row[]> {
  const m = models.manifest;
  const rest = restPoseOf(m, rig);
  const rows: Row[] = requests.map((request, i) => {
    try {
      const { gesture, frames, style } = request;
      if (!Number.isInteger(frames) || frames < 1 || frames > 3000)
        throw new Error(`frames must be an integer from 1 to 3000, not ${frames}`);
      const head = gestureHead(rig, gesture);
      gestureCues(rig, gesture, frames);
      if (!style || style.length !== m.sizes.style)
        throw new Error(
          `the style has ${style?.length} numbers, but the agent's styles have ${m.sizes.style}`,
        );
      if (!Array.from(style).every(Number.isFinite))
        throw new Error('the style holds a number that is not finite');
      const stance =
        request.startPose === undefined ? rest : checkStartPose(rig, request.startPose);
      return {
        request,
        head,
        stance,
        poses: [],
        positions: { frames, data: new Float64Array(frames * 30) },
        tips: options.display ? { frames, data: new Float64Array(frames * 6) } : null,
      };
    } catch (e) {
      throw new Error(`request ${i}: ${(e as Error).message}`);
    }
  });
  const size = models.batch ?? Math.max(1, rows.length);
  const codec = manifestCodec(m, rig);
  const stepper = new ModelStepper(models, rig, codec, size, options.fused);
  const layers = options.display ? new DisplayLayers(rig, codec, m, options.aimCorrection) : null;
  const runner = new BatchRunner(rig, stepper, codec, layers, options.keepPoses);
  for (let from = 0; from < rows.length; from += size)
    await runner.run(rows.slice(from, from + size));
  return rows;
}

/** Steps one batch of rows to the end of its longest gesture. */
class BatchRunner {
  private readonly action = new Float64Array(ACTION_SIZE);
  private readonly start = new Float32Array(ACTION_SIZE);
  private readonly cues = new Float64Array(2);
  private readonly pose: Float64Array;
  private readonly fk;
  private readonly order: Int32Array;
  private readonly tips: [number, number];

  constructor(
    private readonly rig: Rig,
    private readonly stepper: ModelStepper,
    private readonly codec: ActionCodec,
    /** The display layers, or null where only the metric joints are wanted. */
    private readonly layers: DisplayLayers | null,
    private readonly keepPoses: boolean,
  ) {
    this.pose = new Float64Array(rig.joints.length * 4);
    this.fk = createPoseBuffers(rig.joints.length);
    this.tips = [rig.index('LeftHandIndex4'), rig.index('RightHandIndex4')];
    this.order = fkClosure(rig.parents, [...rig.descriptionJoints, ...this.tips]);
  }

  async run(rows: Row[]): Promise<void> {
    const s = this.stepper;
    rows.forEach((row, i) => {
      const { gesture, frames, style } = row.request;
      startAction(this.codec, row.stance, this.start);
      const cues = gestureCues(this.rig, gesture, frames, this.cues);
      s.condition.write(s.conditionRow(i), style, this.start, cues);
      s.noise(i).fill(0);
      s.reset(i, this.start);
    });
    const longest = Math.max(...rows.map((r) => r.request.frames));
    for (let t = 1; t <= longest; t++) {
      rows.forEach((row, i) => {
        const n = row.request.frames;
        const objective = s.objective(i);
        for (let k = 0; k < 5; k++) objective[k] = row.head[k];
        objective[5] = Math.min(t, n) / n; // a row past its end idles at its last objective
      });
      await s.run();
      rows.forEach((row, i) => {
        if (t <= row.request.frames) this.record(row, i, t);
      });
    }
  }

  private record(row: Row, i: number, t: number): void {
    const s = this.stepper;
    const alpha = s.alpha(i),
      beta = s.beta(i);
    for (let k = 0; k < ACTION_SIZE; k++) this.action[k] = alpha[k] / (alpha[k] + beta[k]);
    s.carry(i, this.action);
    const { gesture, frames } = row.request;
    if (this.layers)
      this.layers.compose(row.stance, this.action, gesture, t / frames, this.pose, i);
    else {
      this.pose.set(row.stance);
      setActionJoints(this.codec, this.action, this.pose);
    }
    if (this.keepPoses) row.poses.push(Float64Array.from(this.pose));
    const { offsets, parents, descriptionJoints: dj } = this.rig;
    const p = fkJoints(this.fk, this.pose, offsets, parents, this.order).positions;
    const positions = row.positions.data;
    for (let k = 0; k < dj.length; k++)
      for (let c = 0; c < 3; c++) positions[(t - 1) * 30 + k * 3 + c] = p[dj[k] * 3 + c];
    const tips = row.tips?.data;
    if (tips)
      for (let side = 0; side < 2; side++)
        for (let c = 0; c < 3; c++) tips[(t - 1) * 6 + side * 3 + c] = p[this.tips[side] * 3 + c];
  }
}
