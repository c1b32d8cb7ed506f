/**
 * What every portrayal is scored on: the ten metric joints' positions and the two index
 * fingertips per frame, in the root frame (the shapes the metrics take), from local poses.
 */
import type { PositionSequence, TipSequence } from '../metrics/index.ts';
import { createPoseBuffers, fkClosure, fkJoints } from '../rig/fk.ts';
import type { Rig } from '../rig/rig.ts';

export interface Motion {
  positions: PositionSequence;
  tips: TipSequence;
}

/** The joints FK must visit for a Motion: the metric joints, the fingertips and their ancestors. */
export function motionJoints(rig: Rig): Int32Array {
  return fkClosure(rig.parents, [...rig.descriptionJoints, ...fingertipJoints(rig)]);
}

function fingertipJoints(rig: Rig): [number, number] {
  return [rig.index('LeftHandIndex4'), rig.index('RightHandIndex4')];
}

/** The Motion of local poses [J * 4] per frame, by one FK pass a frame over motionJoints. */
export function motionOfPoses(rig: Rig, poses: readonly ArrayLike<number>[]): Motion {
  const order = motionJoints(rig);
  const tips = fingertipJoints(rig);
  const dj = rig.descriptionJoints;
  const fk = createPoseBuffers(rig.joints.length);
  const n = poses.length;
  const positions = new Float64Array(n * 30);
  const fingertips = new Float64Array(n * 6);
  poses.forEach((pose, t) => {
    const p = fkJoints(fk, pose as Float64Array, rig.offsets, rig.parents, order).positions;
    for (let k = 0; k < dj.length; k++)
      for (let c = 0; c < 3; c++) positions[t * 30 + k * 3 + c] = p[dj[k] * 3 + c];
    for (let s = 0; s < 2; s++)
      for (let c = 0; c < 3; c++) fingertips[t * 6 + s * 3 + c] = p[tips[s] * 3 + c];
  });
  return { positions: { frames: n, data: positions }, tips: { frames: n, data: fingertips } };
}
