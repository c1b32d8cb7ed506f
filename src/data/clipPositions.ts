/**
 * A clip's metric joints, frame by frame: the positions every metric of docs/contract.md,
 * "Metrics" is computed over, from a clip's rotations or from descriptions.
 */
import type { PositionSequence } from '../metrics/index.ts';
import { describeLocalPose } from '../rig/description.ts';
import type { Rig } from '../rig/rig.ts';
import { clipPoses, type Clip } from './clip.ts';

/** Positions of the description joints, frame by frame, from descriptions [DESCRIPTION_SIZE] per frame. */
export function positionsFromDescriptions(descriptions: ArrayLike<number>[]): PositionSequence {
  const data = new Float64Array(descriptions.length * 30);
  descriptions.forEach((d, t) => {
    for (let k = 0; k < 30; k++) data[t * 30 + k] = d[12 + k];
  });
  return { frames: descriptions.length, data };
}

/** Positions of the 10 description joints in each frame of a clip (root frame, metres). */
export function clipPositions(rig: Rig, clip: Clip): PositionSequence {
  return positionsFromDescriptions(
    clipPoses(rig, clip, clip.name).map((p) => describeLocalPose(rig, p)),
  );
}
