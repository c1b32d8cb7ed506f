/**
 * Joint-position sequences the metrics run on: [frames][10][3] in metres (root frame), stored
 * flat as frames * 30 numbers. Validation names the problem instead of returning NaN.
 */
export const SEQUENCE_JOINTS = 10;
export const FRAME_SIZE = SEQUENCE_JOINTS * 3;

export interface PositionSequence {
  readonly frames: number;
  /** [frames * 30] */
  readonly data: Float64Array;
}

export class MetricInputError extends Error {
  override name = 'MetricInputError';
}

/** Checks shape and values of a nested [frames][10][3] array and flattens it. */
export function toSequence(value: unknown, name: string, minFrames = 1): PositionSequence {
  return toPoints(value, name, minFrames, SEQUENCE_JOINTS, 'joint', 'joints');
}

/**
 * The two index fingertips (HandIndex4) per frame, [frames][2][3] (left, right) in metres, in the
 * root frame of the positions they go with, stored flat as frames * 6 numbers.
 */
export const TIP_COUNT = 2;
export const TIP_FRAME_SIZE = TIP_COUNT * 3;

export interface TipSequence {
  readonly frames: number;
  /** [frames * 6] */
  readonly data: Float64Array;
}

/** Checks shape and values of a nested [frames][2][3] array of fingertips and flattens it. */
export function toTipSequence(value: unknown, name: string): TipSequence {
  return toPoints(value, name, 1, TIP_COUNT, 'fingertip', 'fingertips (left, right)');
}

/** Tips that go with `frames` frames of positions: the right size, every value finite. */
export function checkTips(tips: TipSequence, frames: number, name = 'tips'): void {
  if (tips.data.length !== tips.frames * TIP_FRAME_SIZE)
    throw new MetricInputError(`${name}: expected shape [frames][2][3]`);
  if (tips.frames !== frames)
    throw new MetricInputError(`positions have ${frames} frames but ${name} has ${tips.frames}`);
  for (let i = 0; i < tips.data.length; i++) {
    if (!Number.isFinite(tips.data[i])) {
      throw new MetricInputError(
        `${name}: frame ${Math.floor(i / TIP_FRAME_SIZE)} holds NaN or Infinity`,
      );
    }
  }
}

export function checkArm(arm: string): asserts arm is 'left' | 'right' {
  if (arm !== 'left' && arm !== 'right')
    throw new MetricInputError(`arm must be 'left' or 'right', not ${String(arm)}`);
}

function toPoints(
  value: unknown,
  name: string,
  minFrames: number,
  count: number,
  point: string,
  points: string,
): { frames: number; data: Float64Array } {
  if (!Array.isArray(value))
    throw new MetricInputError(`${name}: expected an array of frames [frames][${count}][3]`);
  if (value.length < minFrames) {
    throw new MetricInputError(`${name}: needs at least ${minFrames} frames, got ${value.length}`);
  }
  const size = count * 3;
  const data = new Float64Array(value.length * size);
  value.forEach((frame: unknown, t: number) => {
    if (!Array.isArray(frame) || frame.length !== count) {
      throw new MetricInputError(`${name}: frame ${t} must hold ${count} ${points} of [x, y, z]`);
    }
    frame.forEach((joint: unknown, j: number) => {
      if (!Array.isArray(joint) || joint.length !== 3) {
        throw new MetricInputError(`${name}: frame ${t} ${point} ${j} must be [x, y, z]`);
      }
      for (let c = 0; c < 3; c++) {
        const v = joint[c];
        if (typeof v !== 'number' || !Number.isFinite(v)) {
          throw new MetricInputError(`${name}: frame ${t} holds NaN, Infinity or a non-number`);
        }
        data[t * size + j * 3 + c] = v;
      }
    });
  });
  return { frames: value.length, data };
}

export function checkMinFrames(x: PositionSequence, name: string, minFrames: number): void {
  if (x.frames < minFrames)
    throw new MetricInputError(`${name}: needs at least ${minFrames} frames, got ${x.frames}`);
}

export function checkSameLength(gen: PositionSequence, ref: PositionSequence): void {
  if (gen.frames !== ref.frames) {
    throw new MetricInputError(`gen has ${gen.frames} frames but ref has ${ref.frames}`);
  }
}
