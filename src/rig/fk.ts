/**
 * Forward kinematics over a parents array; the root sits at the origin of the root frame.
 * Offsets are in world axes of the identity-rest rig, so each joint is its parent's position
 * plus the parent's global rotation applied to the offset.
 */
import { mul, mulVec, type Vec } from './quat.ts';
import type { Rig } from './rig.ts';

export interface PoseBuffers {
  /** [J * 4] global rotations. */
  rotations: Float64Array;
  /** [J * 3] global positions. */
  positions: Float64Array;
}

export function createPoseBuffers(jointCount: number): PoseBuffers {
  return {
    rotations: new Float64Array(jointCount * 4),
    positions: new Float64Array(jointCount * 3),
  };
}

const fullOrders = new WeakMap<Int32Array, Int32Array>();

/** Fills `out` from local rotations [J * 4]. Allocates nothing (after a rig's first call). */
export function fk(out: PoseBuffers, local: Vec, offsets: Vec, parents: Int32Array): PoseBuffers {
  let order = fullOrders.get(parents);
  if (!order) fullOrders.set(parents, (order = Int32Array.from(parents, (_, j) => j)));
  return fkJoints(out, local, offsets, parents, order);
}

export function fkRig(
  rig: Rig,
  local: Vec,
  out = createPoseBuffers(rig.joints.length),
): PoseBuffers {
  return fk(out, local, rig.offsets, rig.parents);
}

/** The joints FK must visit to place `targets`: they and their ancestors, parents first. */
export function fkClosure(parents: Int32Array, targets: ArrayLike<number>): Int32Array {
  const needed = new Set<number>();
  for (const t of Array.from(targets)) for (let j = t; j >= 0; j = parents[j]) needed.add(j);
  // Rig order puts every parent before its children.
  return Int32Array.from([...needed].sort((a, b) => a - b));
}

/**
 * FK over the joints in `order` only (from fkClosure); the entries of other joints in `out`
 * are left as they were. Allocates nothing.
 */
export function fkJoints(
  out: PoseBuffers,
  local: Vec,
  offsets: Vec,
  parents: Int32Array,
  order: Int32Array,
): PoseBuffers {
  const { rotations, positions } = out;
  for (let i = 0; i < order.length; i++) {
    const j = order[i],
      p = parents[j];
    if (p < 0) {
      for (let k = 0; k < 4; k++) rotations[j * 4 + k] = local[j * 4 + k];
      positions[j * 3] = positions[j * 3 + 1] = positions[j * 3 + 2] = 0;
      continue;
    }
    mul(rotations, j * 4, rotations, p * 4, local, j * 4);
    mulVec(positions, j * 3, rotations, p * 4, offsets, j * 3);
    positions[j * 3] += positions[p * 3];
    positions[j * 3 + 1] += positions[p * 3 + 1];
    positions[j * 3 + 2] += positions[p * 3 + 2];
  }
  return out;
}
