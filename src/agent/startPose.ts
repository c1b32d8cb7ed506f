/**
 * The pose a gesture starts from (docs/contract.md, "Condition"): a full local pose [J * 4],
 * the manifest's restPose by default, the character's current pose, or one the caller gives
 * (the frame of an idle clip). The models read it as an action clamped to [0, 1]; the joints
 * outside the action keep the start pose's rotations while the gesture runs.
 */
import { encodePose, type ActionCodec } from '../rig/codec.ts';
import { foldHips } from '../rig/pose.ts';
import type { Rig } from '../rig/rig.ts';
import type { AgentManifest } from './manifest.ts';

/**
 * A copy of a caller's local pose, checked (J unit rotations), normalised, and with the hips'
 * rotation folded into the joints below them, as in the training clips (the action has no hips).
 */
export function checkStartPose(
  rig: Rig,
  pose: ArrayLike<number>,
  what = 'startPose',
): Float64Array {
  const n = rig.joints.length;
  if (!pose || typeof pose.length !== 'number' || pose.length !== n * 4)
    throw new Error(
      `${what} must be a local pose of ${n} rotations (${n * 4} numbers), not ${pose?.length ?? typeof pose} numbers`,
    );
  const out = new Float64Array(n * 4);
  for (let j = 0; j < n; j++) {
    const o = j * 4;
    const norm = Math.hypot(pose[o], pose[o + 1], pose[o + 2], pose[o + 3]);
    if (!(Math.abs(norm - 1) < 1e-3))
      throw new Error(`${what}: joint ${j} (${rig.joints[j]}) is not a unit rotation [w, x, y, z]`);
    for (let k = 0; k < 4; k++) out[o + k] = pose[o + k] / norm;
  }
  foldHips(rig, out, out);
  return out;
}

/** The manifest's restPose as a local pose [J * 4] (checked like a caller's start pose). */
export function restPoseOf(manifest: AgentManifest, rig: Rig): Float64Array {
  return checkStartPose(rig, manifest.restPose.flat(), 'agent.json restPose');
}

/** The start action of a pose: its action joints encoded and clamped to [0, 1]. Allocates nothing. */
export function startAction(
  codec: ActionCodec,
  pose: ArrayLike<number>,
  out: Float32Array,
): Float32Array {
  encodePose(codec, pose as Float64Array, out);
  for (let k = 0; k < out.length; k++) out[k] = Math.min(1, Math.max(0, out[k]));
  return out;
}
