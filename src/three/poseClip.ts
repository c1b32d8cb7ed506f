/**
 * A canonical motion (local poses of the canonical rig, one per frame) as a three.js
 * AnimationClip for one bound character: each frame is posed through the binding and its bones'
 * rotations become quaternion tracks, so the character's own AnimationMixer plays it. This is how
 * a motion imported onto the canonical rig (a Mixamo idle from another file, say) or built on it
 * (breathingIdle) plays on any Mixamo character.
 */
import { AnimationClip, QuaternionKeyframeTrack, type Quaternion } from 'three';
import type { MixamoBinding } from './MixamoBinding.ts';

export function poseClip(
  binding: MixamoBinding,
  poses: readonly ArrayLike<number>[],
  fps: number,
  name: string,
): AnimationClip {
  const size = binding.rig.joints.length * 4;
  if (poses.length < 2)
    throw new Error(`poseClip: a clip needs 2 or more poses, not ${poses.length}`);
  poses.forEach((pose, t) => {
    if (pose.length !== size)
      throw new Error(`poseClip: pose ${t} has ${pose.length} numbers, not ${size}`);
  });
  if (!(fps > 0)) throw new Error(`poseClip: fps must be positive, not ${fps}`);
  const bones = binding.joints.map((b) => b.bone);
  // Posing through the binding moves the bones: keep their pose to put back.
  const saved: Quaternion[] = bones.map((b) => b.quaternion.clone());
  const values = bones.map(() => new Float32Array(poses.length * 4));
  const times = Float32Array.from(poses, (_, t) => t / fps);
  try {
    poses.forEach((pose, t) => {
      binding.update(pose as Float64Array);
      bones.forEach((bone, k) => bone.quaternion.toArray(values[k], t * 4));
    });
  } finally {
    bones.forEach((bone, k) => bone.quaternion.copy(saved[k]));
  }
  // Tracks name bones by uuid: Mixamo names ('mixamorig:Hips') hold characters that three.js's
  // track-name parser reserves.
  const tracks = bones.map(
    (bone, k) => new QuaternionKeyframeTrack(`${bone.uuid}.quaternion`, times, values[k]),
  );
  return new AnimationClip(name, (poses.length - 1) / fps, tracks);
}
