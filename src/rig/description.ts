/**
 * The description d (the paper's Table 2): effector unit vectors for the eyes and index fingers,
 * then positions of the description joints, in the root frame.
 */
import { fkRig, fkClosure, fkJoints, createPoseBuffers, type PoseBuffers } from './fk.ts';
import { mulVec, type Vec } from './quat.ts';
import type { Rig } from './rig.ts';

/** d's layout (as sizes.py and description.py): the effectors' unit vectors, 3 numbers each in
 * rig.effectors' order, then the description joints' positions, 3 each in rig.descriptionJoints'. */
export const DESCRIPTION_EFFECTORS = 4;
export const DESCRIPTION_JOINTS = 10;
export const DESCRIPTION_POSITIONS_OFFSET = DESCRIPTION_EFFECTORS * 3;
export const DESCRIPTION_POSITIONS_SIZE = DESCRIPTION_JOINTS * 3;
export const DESCRIPTION_SIZE = DESCRIPTION_POSITIONS_OFFSET + DESCRIPTION_POSITIONS_SIZE;

/** Where joint `name`'s position [3] starts in d; it must be one of the rig's description joints. */
export function descriptionPositionOffset(rig: Rig, name: string): number {
  const k = rig.descriptionJoints.indexOf(rig.index(name));
  if (k < 0) throw new Error(`'${name}' is not one of the description's joints`);
  return DESCRIPTION_POSITIONS_OFFSET + k * 3;
}

/** The positions part of d [DESCRIPTION_POSITIONS_SIZE] (a view). */
export function descriptionPositions(d: Float64Array): Float64Array {
  return d.subarray(DESCRIPTION_POSITIONS_OFFSET, DESCRIPTION_SIZE);
}

export function describePose(
  rig: Rig,
  pose: PoseBuffers,
  out: Vec = new Float64Array(DESCRIPTION_SIZE),
  o = 0,
): Vec {
  const eff = rig.effectorJoints;
  for (let e = 0; e < eff.length; e++) {
    mulVec(out, o + e * 3, pose.rotations, eff[e] * 4, rig.effectorAxes, e * 3);
  }
  const base = o + eff.length * 3;
  const dj = rig.descriptionJoints;
  for (let k = 0; k < dj.length; k++) {
    for (let c = 0; c < 3; c++) out[base + k * 3 + c] = pose.positions[dj[k] * 3 + c];
  }
  return out;
}

/** Description of a full local pose [J * 4]. */
export function describeLocalPose(
  rig: Rig,
  local: Vec,
  out: Vec = new Float64Array(DESCRIPTION_SIZE),
  scratch: PoseBuffers = createPoseBuffers(rig.joints.length),
): Vec {
  return describePose(rig, fkRig(rig, local, scratch), out);
}

/**
 * A description function that runs FK only over the joints the description depends on (18 of
 * the rig's 67: hips, spine, head and eyes, the arms to the index base), for per-frame use. The
 * scratch buffers hold the FK of those joints afterwards.
 */
export function createDescriber(rig: Rig): (local: Vec, out: Vec, scratch: PoseBuffers) => Vec {
  const order = fkClosure(rig.parents, [...rig.descriptionJoints, ...rig.effectorJoints]);
  return (local, out, scratch) =>
    describePose(rig, fkJoints(scratch, local, rig.offsets, rig.parents, order), out);
}
