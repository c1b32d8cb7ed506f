/**
 * One step's work for a pool, as flat typed arrays: the rows stepped (agents), each row's
 * objective and gesture (for the display layers), the rows whose models' state resets first, and
 * the rows whose condition is written (a gesture's condition is constant: it is sent once, at
 * the gesture's first step, and the models' side keeps it). Plain data, so that it crosses to a worker as it is (agent/workerEngine.ts);
 * the step's results come back the same way (`StepOutput`).
 */
import { ACTION_SIZE } from '../rig/codec.ts';
import { DESCRIPTION_SIZE } from '../rig/description.ts';
import { OBJECTIVE_SIZE, type Gesture } from '../rig/objective.ts';

/** A gesture for the display layers: kind (0 none, 1 point, 2 wave), arm (0 left, 1 right), x, y, z of a point's target or a wave's exaggeration, progress t / N. */
export const GESTURE_ROW = 6;
/** Where a gesture row holds the progress t / N. */
export const GESTURE_PROGRESS = 5;

export interface StepBatch {
  /** Rows stepped, in order: each an agent's index. */
  count: number;
  rows: Int32Array;
  /** [count * OBJECTIVE_SIZE] objectives o_t. */
  objectives: Float32Array;
  /** Positions in the batch of the rows whose condition c is written before the step, and their conditions [conditionCount * C]. */
  conditionCount: number;
  conditioned: Int32Array;
  conditions: Float32Array;
  /** [count * GESTURE_ROW] the gesture each row's pose is composed with. */
  gestures: Float64Array;
  /** Positions in the batch (not agents) of the rows whose state resets before the step. */
  resetCount: number;
  resets: Int32Array;
  /** [resetCount * ACTION_SIZE] their start actions, and [resetCount * J * 4] their stances. */
  starts: Float32Array;
  stances: Float64Array;
  /** [count * Z] noise given by the caller, or null: the pool's seeded draws (zero without a seed). */
  noise: Float32Array | null;
}

/** Per row of the batch, in its order: the composed pose [J * 4], its description [DESCRIPTION_SIZE], the action [ACTION_SIZE]. */
export interface StepOutput {
  poses: Float64Array;
  descriptions: Float64Array;
  actions: Float32Array;
}

export function createOutput(rows: number, poseSize: number): StepOutput {
  return {
    poses: new Float64Array(rows * poseSize),
    descriptions: new Float64Array(rows * DESCRIPTION_SIZE),
    actions: new Float32Array(rows * ACTION_SIZE),
  };
}

/**
 * Views of each row of an output that lasts (the in-thread engine's, written step after step),
 * made once: rows are then composed into and copied out of in place, whole (memcpy), with no
 * view made per step.
 */
export class OutputViews {
  readonly poses: Float64Array[];
  readonly descriptions: Float64Array[];
  readonly actions: Float32Array[];

  constructor(readonly out: StepOutput) {
    const rows = out.actions.length / ACTION_SIZE;
    const p = out.poses.length / rows;
    const view = <T extends Float32Array | Float64Array>(a: T, width: number) =>
      Array.from({ length: rows }, (_, k) => a.subarray(k * width, (k + 1) * width) as T);
    this.poses = view(out.poses, p);
    this.descriptions = view(out.descriptions, DESCRIPTION_SIZE);
    this.actions = view(out.actions, ACTION_SIZE);
  }
}

/** A batch of up to `rows` rows, written in place step after step (a step allocates nothing). */
export class BatchWriter implements StepBatch {
  count = 0;
  resetCount = 0;
  conditionCount = 0;
  noise: Float32Array | null = null;
  readonly rows: Int32Array;
  readonly objectives: Float32Array;
  readonly conditioned: Int32Array;
  readonly conditions: Float32Array;
  readonly gestures: Float64Array;
  readonly resets: Int32Array;
  readonly starts: Float32Array;
  readonly stances: Float64Array;

  constructor(
    rows: number,
    readonly conditionSize: number,
    readonly poseSize: number,
  ) {
    this.rows = new Int32Array(rows);
    this.objectives = new Float32Array(rows * OBJECTIVE_SIZE);
    this.conditioned = new Int32Array(rows);
    this.conditions = new Float32Array(rows * conditionSize);
    this.gestures = new Float64Array(rows * GESTURE_ROW);
    this.resets = new Int32Array(rows);
    this.starts = new Float32Array(rows * ACTION_SIZE);
    this.stances = new Float64Array(rows * poseSize);
  }

  clear(noise: Float32Array | null = null): void {
    this.count = 0;
    this.resetCount = 0;
    this.conditionCount = 0;
    this.noise = noise;
  }

  /**
   * Adds agent `index` as the next row, its gesture at progress t / frames and its objective:
   * the head (OBJECTIVE_SIZE - 1 numbers) and the progress, or OBJECTIVE_SIZE numbers of
   * `objective` from `at` where `head` is null. Returns the row's position in the batch. (The
   * progress is taken as two integers: a fraction passed as an argument is a boxed number.)
   */
  add(
    index: number,
    gesture: Gesture | null,
    t: number,
    frames: number,
    head: ArrayLike<number> | null,
    objective?: ArrayLike<number>,
    at = 0,
  ): number {
    const k = this.count++;
    this.rows[k] = index;
    writeGesture(gesture, this.gestures, k * GESTURE_ROW);
    if (gesture) this.gestures[k * GESTURE_ROW + GESTURE_PROGRESS] = t / frames;
    const o = this.objectives,
      ok = k * OBJECTIVE_SIZE;
    if (head) {
      for (let j = 0; j < OBJECTIVE_SIZE - 1; j++) o[ok + j] = head[j];
      o[ok + OBJECTIVE_SIZE - 1] = t / frames;
    } else for (let j = 0; j < OBJECTIVE_SIZE; j++) o[ok + j] = objective![at + j];
    return k;
  }

  /** Row k's condition is written before the step: C numbers of `condition` from `at`. */
  condition(k: number, condition: ArrayLike<number>, at = 0): void {
    const r = this.conditionCount++;
    this.conditioned[r] = k;
    const c = this.conditions,
      size = this.conditionSize;
    for (let j = 0; j < size; j++) c[r * size + j] = condition[at + j];
  }

  /** Row k resets from `start` [ACTION_SIZE] before the step, its pose composed over `stance` from then on. */
  reset(k: number, start: ArrayLike<number>, stance: ArrayLike<number>): void {
    const r = this.resetCount++;
    this.resets[r] = k;
    this.starts.set(start, r * ACTION_SIZE);
    this.stances.set(stance, r * this.poseSize);
  }

  /** The batch trimmed to its rows, in arrays of its own (for a postMessage that transfers them). */
  detach(): StepBatch {
    const take = <T extends Float32Array | Float64Array | Int32Array>(a: T, n: number) =>
      a.slice(0, n) as T;
    return {
      count: this.count,
      rows: take(this.rows, this.count),
      objectives: take(this.objectives, this.count * OBJECTIVE_SIZE),
      conditionCount: this.conditionCount,
      conditioned: take(this.conditioned, this.conditionCount),
      conditions: take(this.conditions, this.conditionCount * this.conditionSize),
      gestures: take(this.gestures, this.count * GESTURE_ROW),
      resetCount: this.resetCount,
      resets: take(this.resets, this.resetCount),
      starts: take(this.starts, this.resetCount * ACTION_SIZE),
      stances: take(this.stances, this.resetCount * this.poseSize),
      noise: this.noise && this.noise.slice(),
    };
  }
}

/**
 * dst[dstAt ...] = the n numbers of src from srcAt, in a loop (a subarray would make a view);
 * one function per array type, so that each stays monomorphic wherever it is called from.
 */
export function copy32(
  dst: Float32Array,
  dstAt: number,
  src: Float32Array,
  srcAt: number,
  n: number,
): void {
  for (let j = 0; j < n; j++) dst[dstAt + j] = src[srcAt + j];
}

export function copy64(
  dst: Float64Array,
  dstAt: number,
  src: Float64Array,
  srcAt: number,
  n: number,
): void {
  for (let j = 0; j < n; j++) dst[dstAt + j] = src[srcAt + j];
}

/** The buffers of a batch or output, for postMessage's transfer list. */
export function buffersOf(x: StepBatch | StepOutput): ArrayBuffer[] {
  const arrays =
    'rows' in x
      ? [
          x.rows,
          x.objectives,
          x.conditioned,
          x.conditions,
          x.gestures,
          x.resets,
          x.starts,
          x.stances,
          x.noise,
        ]
      : [x.poses, x.descriptions, x.actions];
  return arrays.filter((a) => a !== null).map((a) => a.buffer as ArrayBuffer);
}

/** Row `o` of `out`: the gesture's kind, arm and target or exaggeration; its progress is the caller's. */
function writeGesture(g: Gesture | null, out: Float64Array, o: number): void {
  out.fill(0, o, o + GESTURE_ROW);
  if (!g) return;
  out[o] = g.type === 'point' ? 1 : 2;
  out[o + 1] = g.arm === 'left' ? 0 : 1;
  if (g.type === 'point') for (let k = 0; k < 3; k++) out[o + 2 + k] = g.target[k];
  else out[o + 2] = g.exaggeration;
}

/**
 * The gesture of row `o` of `rows`, reusing `last` (the caller's own, from its last call for the
 * same row) where it is of the same kind and arm: a gesture lasts many steps, and a point whose
 * target moves has it updated in place, so that neither is rebuilt at every step.
 */
export function readGesture(rows: Float64Array, o: number, last: Gesture | null): Gesture | null {
  const kind = rows[o];
  if (kind === 0) return null;
  const arm = rows[o + 1] === 0 ? 'left' : 'right';
  if (kind === 1) {
    if (last?.type === 'point' && last.arm === arm) {
      const t = last.target as number[];
      for (let k = 0; k < 3; k++) t[k] = rows[o + 2 + k];
      return last;
    }
    return { type: 'point', arm, target: [rows[o + 2], rows[o + 3], rows[o + 4]] };
  }
  const exaggeration = rows[o + 2];
  if (last?.type === 'wave' && last.arm === arm && last.exaggeration === exaggeration) return last;
  return { type: 'wave', arm, exaggeration };
}
