/**
 * The 42-dim description d (the paper's Table 2): effector unit vectors for the eyes and index
 * fingers (12), then positions of the 10 description joints (30), in the root frame.
 */
import { fkRig, fkClosure, fkJoints, createPoseBuffers, type PoseBuffers } from './fk.ts';
import { mulVec, type Vec } from './quat.ts';
import type { Rig } from './rig.ts';

export const DESCRIPTION_SIZE = 42;

export function describePose(
  rig: Rig,
  pose: PoseBuffers,
  out: Vec = new Float64Array(42),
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
  out: Vec = new Float64Array(42),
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
