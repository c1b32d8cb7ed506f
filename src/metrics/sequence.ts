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
  if (!Array.isArray(value))
    throw new MetricInputError(`${name}: expected an array of frames [frames][10][3]`);
  if (value.length < minFrames) {
    throw new MetricInputError(`${name}: needs at least ${minFrames} frames, got ${value.length}`);
  }
  const data = new Float64Array(value.length * FRAME_SIZE);
  value.forEach((frame: unknown, t: number) => {
    if (!Array.isArray(frame) || frame.length !== SEQUENCE_JOINTS) {
      throw new MetricInputError(
        `${name}: frame ${t} must hold ${SEQUENCE_JOINTS} joints of [x, y, z]`,
      );
    }
    frame.forEach((joint: unknown, j: number) => {
      if (!Array.isArray(joint) || joint.length !== 3) {
        throw new MetricInputError(`${name}: frame ${t} joint ${j} must be [x, y, z]`);
      }
      for (let c = 0; c < 3; c++) {
        const v = joint[c];
        if (typeof v !== 'number' || !Number.isFinite(v)) {
          throw new MetricInputError(`${name}: frame ${t} holds NaN, Infinity or a non-number`);
        }
        data[t * FRAME_SIZE + j * 3 + c] = v;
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
