/**
 * Resampling a motion in time to another length: each joint's local rotation is slerped between
 * the two source frames around the new frame's time (frame k of N at source time k (F - 1) / (N - 1)),
 * so every resampled frame is a pose of the rig, with its bone lengths.
 */
import { blendPoses } from '../rig/pose.ts';

/** Local poses [J * 4] per frame, resampled to `frames` frames; the first and last frames are kept. */
export function resamplePoses(
  poses: readonly Float64Array[],
  frames: number,
  joints?: ArrayLike<number>,
): Float64Array[] {
  if (poses.length === 0) throw new Error('cannot resample a motion of no frames');
  if (!Number.isInteger(frames) || frames < 1)
    throw new Error(`frames must be a positive integer, not ${frames}`);
  const last = poses.length - 1;
  return Array.from({ length: frames }, (_, k) => {
    const at = frames === 1 ? 0 : (k * last) / (frames - 1);
    const i = Math.min(Math.floor(at), Math.max(0, last - 1));
    const s = at - i;
    const out = Float64Array.from(poses[i]);
    if (s > 0 && i < last) blendPoses(poses[i], poses[i + 1], s, out, joints);
    return out;
  });
}
