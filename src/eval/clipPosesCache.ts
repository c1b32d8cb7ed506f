/**
 * A clip's local poses, parsed and renormalised once per clip object: the evaluation reads each
 * training clip again for every clip it is a candidate for.
 */
import { clipPoses, type Clip } from '../data/clip.ts';
import type { Rig } from '../rig/rig.ts';
import { motionOfPoses, type Motion } from './motion.ts';

const cache = new WeakMap<Clip, Float64Array[]>();

export function posesOf(rig: Rig, clip: Clip): Float64Array[] {
  let poses = cache.get(clip);
  if (!poses) cache.set(clip, (poses = clipPoses(rig, clip, clip.name)));
  return poses;
}

/** The clip's own motion: the reference its portrayals are scored against. */
export function clipMotion(rig: Rig, clip: Clip): Motion {
  return motionOfPoses(rig, posesOf(rig, clip));
}
