/**
 * What a point aims at: a fixed point, or a moving one read at every step while the point
 * reaches and holds. A moving target is a function returning a point in the embedder's root
 * frame, or an object whose world position can be read with `getWorldPosition(v)` (a three.js
 * Object3D, with no dependency on three here), taken in the frame of a character standing at
 * the world's origin facing +Z: [x, y - rootHeight, z].
 */
import { shown } from './shown.ts';

/** What `getWorldPosition` writes to: three.js calls `setFromMatrixPosition`, others may set x, y, z. */
export interface WorldVector {
  x: number;
  y: number;
  z: number;
}

/** An object whose world position can be read, as three.js's `Object3D.getWorldPosition(v)`. */
export interface WorldPositioned {
  getWorldPosition(out: WorldVector): unknown;
}

/** A point's target: three numbers, a function returning them, or an object placed in the world. */
export type PointTarget = ArrayLike<number> | (() => ArrayLike<number>) | WorldPositioned;

/** A vector for any getWorldPosition: three.js's sets it from a matrix, a caller's may set or copy. */
class WorldPoint implements WorldVector {
  x = NaN;
  y = NaN;
  z = NaN;
  set(x: number, y: number, z: number): this {
    this.x = x;
    this.y = y;
    this.z = z;
    return this;
  }
  copy(v: WorldVector): this {
    return this.set(v.x, v.y, v.z);
  }
  setFromMatrixPosition(m: { elements: ArrayLike<number> }): this {
    return this.set(m.elements[12], m.elements[13], m.elements[14]);
  }
}

function isPoint(t: unknown): t is ArrayLike<number> {
  const numbers =
    (Array.isArray(t) || ArrayBuffer.isView(t)) && (t as ArrayLike<unknown>).length === 3;
  return (
    numbers &&
    Array.from(t as ArrayLike<unknown>).every((v) => typeof v === 'number' && Number.isFinite(v))
  );
}

const FORMS =
  'or a function returning them, or an object with getWorldPosition such as a three.js Object3D';

/** A fixed target, checked; throws naming the forms a target takes. */
export function checkTarget(t: unknown): ArrayLike<number> {
  if (!isPoint(t))
    throw new Error(`point: target must be three finite numbers, not ${shown(t)} (${FORMS})`);
  return t;
}

/** Whether `t` is a moving target (a function or a world object), read at every step. */
export function isMovingTarget(t: unknown): t is (() => ArrayLike<number>) | WorldPositioned {
  return (
    typeof t === 'function' ||
    (typeof t === 'object' &&
      t !== null &&
      typeof (t as Partial<WorldPositioned>).getWorldPosition === 'function')
  );
}

/** Reads a moving target, in the embedder's root frame, into a buffer of its own. */
export class TargetReader {
  /** The latest point read. */
  readonly point: Float64Array = new Float64Array(3);
  private readonly world = new WorldPoint();

  constructor(
    private readonly source: (() => ArrayLike<number>) | WorldPositioned,
    private readonly rootHeight: number,
  ) {}

  /** The target now (`point`); throws where the function throws or gives no point. */
  read(): Float64Array {
    const p = this.point;
    if (typeof this.source === 'function') {
      const v = this.source();
      if (!isPoint(v))
        throw new Error(
          `point: the target function returned ${shown(v)}, not three finite numbers`,
        );
      for (let c = 0; c < 3; c++) p[c] = v[c];
      return p;
    }
    const w = this.world.set(NaN, NaN, NaN);
    this.source.getWorldPosition(w);
    p[0] = w.x;
    p[1] = w.y - this.rootHeight;
    p[2] = w.z;
    if (!(Number.isFinite(p[0]) && Number.isFinite(p[1]) && Number.isFinite(p[2])))
      throw new Error(
        `point: the target object's world position is ${shown([w.x, w.y, w.z])}, not three finite numbers`,
      );
    return p;
  }
}
