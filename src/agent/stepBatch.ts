/**
 * One step's work for a pool, as flat typed arrays: the rows stepped (agents), each row's
 * objective, condition and gesture (for the display layers), and the rows whose models' state
 * resets first. Plain data, so that it crosses to a worker as it is (agent/workerEngine.ts);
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
  /** [count * C] conditions c. */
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

/** A batch of up to `rows` rows, written in place step after step (a step allocates nothing). */
export class BatchWriter implements StepBatch {
  count = 0;
  resetCount = 0;
  noise: Float32Array | null = null;
  readonly rows: Int32Array;
  readonly objectives: Float32Array;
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
    this.conditions = new Float32Array(rows * conditionSize);
    this.gestures = new Float64Array(rows * GESTURE_ROW);
    this.resets = new Int32Array(rows);
    this.starts = new Float32Array(rows * ACTION_SIZE);
    this.stances = new Float64Array(rows * poseSize);
  }

  clear(noise: Float32Array | null = null): void {
    this.count = 0;
    this.resetCount = 0;
    this.noise = noise;
  }

  /** Adds agent `index` as the next row; returns its position in the batch. */
  add(index: number, condition: ArrayLike<number>, gesture: Gesture | null, progress: number) {
    const k = this.count++;
    this.rows[k] = index;
    this.conditions.set(condition, k * this.conditionSize);
    writeGesture(gesture, progress, this.gestures, k * GESTURE_ROW);
    return k;
  }

  /** Row k's objective [OBJECTIVE_SIZE] (a view). */
  objective(k: number): Float32Array {
    return this.objectives.subarray(k * OBJECTIVE_SIZE, (k + 1) * OBJECTIVE_SIZE);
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
      conditions: take(this.conditions, this.count * this.conditionSize),
      gestures: take(this.gestures, this.count * GESTURE_ROW),
      resetCount: this.resetCount,
      resets: take(this.resets, this.resetCount),
      starts: take(this.starts, this.resetCount * ACTION_SIZE),
      stances: take(this.stances, this.resetCount * this.poseSize),
      noise: this.noise && this.noise.slice(),
    };
  }
}

/** The buffers of a batch or output, for postMessage's transfer list. */
export function buffersOf(x: StepBatch | StepOutput): ArrayBuffer[] {
  const arrays =
    'rows' in x
      ? [x.rows, x.objectives, x.conditions, x.gestures, x.resets, x.starts, x.stances, x.noise]
      : [x.poses, x.descriptions, x.actions];
  return arrays.filter((a) => a !== null).map((a) => a.buffer as ArrayBuffer);
}

function writeGesture(g: Gesture | null, progress: number, out: Float64Array, o: number): void {
  out.fill(0, o, o + GESTURE_ROW);
  if (!g) return;
  out[o] = g.type === 'point' ? 1 : 2;
  out[o + 1] = g.arm === 'left' ? 0 : 1;
  if (g.type === 'point') for (let k = 0; k < 3; k++) out[o + 2 + k] = g.target[k];
  else out[o + 2] = g.exaggeration;
  out[o + GESTURE_PROGRESS] = progress;
}

/**
 * The gesture of row `o` of `rows`, reusing `last` where it is the same one (a gesture lasts
 * many steps: it is rebuilt only when it changes).
 */
export function readGesture(rows: Float64Array, o: number, last: Gesture | null): Gesture | null {
  const kind = rows[o];
  if (kind === 0) return null;
  const arm = rows[o + 1] === 0 ? 'left' : 'right';
  if (kind === 1) {
    const [x, y, z] = [rows[o + 2], rows[o + 3], rows[o + 4]];
    if (last?.type === 'point' && last.arm === arm) {
      const t = last.target;
      if (t[0] === x && t[1] === y && t[2] === z) return last;
    }
    return { type: 'point', arm, target: [x, y, z] };
  }
  const exaggeration = rows[o + 2];
  if (last?.type === 'wave' && last.arm === arm && last.exaggeration === exaggeration) return last;
  return { type: 'wave', arm, exaggeration };
}
