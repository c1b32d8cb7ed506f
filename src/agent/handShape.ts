/**
 * The hand shape (docs/contract.md, "agent.json"): fingers are not in the action, so the runtime
 * blends them from the stance's towards the behaviour's mean finger pose (taken from the training
 * clips at export, `handShapes` in agent.json), weighted by the gesture's progress: up over the
 * first quarter, down over the last.
 */
import type { Arm } from '../rig/objective.ts';
import { blendPoses } from '../rig/pose.ts';
import type { Rig } from '../rig/rig.ts';
import { ManifestError } from './manifestError.ts';

export interface HandShapesFile {
  joints: Record<Arm, string[]>;
  point: Record<Arm, number[][]>;
  wave: Record<Arm, number[][]>;
}

export interface HandShapes {
  joints: Record<Arm, Int32Array>;
  /** Full poses [J * 4]: neutral everywhere but the fingers, which hold the shape. */
  poses: Record<'point' | 'wave', Record<Arm, Float64Array>>;
}

export function parseHandShapes(rig: Rig, file: HandShapesFile): HandShapes {
  const arms: Arm[] = ['left', 'right'];
  const joints = {} as Record<Arm, Int32Array>;
  for (const arm of arms) {
    const names = file.joints?.[arm];
    if (!Array.isArray(names))
      throw new ManifestError(`agent.json: handShapes.joints.${arm} is missing`);
    joints[arm] = Int32Array.from(names, (n) => {
      if (!rig.joints.includes(n))
        throw new ManifestError(`agent.json: hand-shape joint '${n}' is not in the rig`);
      return rig.index(n);
    });
  }
  const poses = {} as HandShapes['poses'];
  for (const kind of ['point', 'wave'] as const) {
    poses[kind] = {} as Record<Arm, Float64Array>;
    for (const arm of arms) {
      const q = file[kind]?.[arm];
      if (!Array.isArray(q) || q.length !== joints[arm].length)
        throw new ManifestError(
          `agent.json: handShapes.${kind}.${arm} must hold ${joints[arm].length} rotations`,
        );
      const pose = Float64Array.from(rig.neutral);
      q.forEach((r, k) => {
        const n = Array.isArray(r) ? Math.hypot(...r) : NaN;
        if (r.length !== 4 || !(n > 0.5 && n < 2))
          throw new ManifestError(`agent.json: handShapes.${kind}.${arm}[${k}] is not a rotation`);
        pose.set(
          r.map((v) => v / n),
          joints[arm][k] * 4,
        );
      });
      poses[kind][arm] = pose;
    }
  }
  return { joints, poses };
}

const smoothstep = (x: number) => (x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x));

/** How much of the shape shows at progress p = t/N. */
export function handShapeWeight(p: number): number {
  return smoothstep(p / 0.25) * smoothstep((1 - p) / 0.25);
}

/**
 * Turns the gesturing hand's fingers in `pose` (in place) from the rotations they hold (the
 * stance's) towards the shape, by its weight at progress p.
 */
export function applyHandShape(
  shapes: HandShapes,
  kind: 'point' | 'wave',
  arm: Arm,
  p: number,
  pose: Float64Array,
): void {
  blendPoses(pose, shapes.poses[kind][arm], handShapeWeight(p), pose, shapes.joints[arm]);
}
