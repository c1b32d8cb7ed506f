/**
 * Samples a file's animation onto the canonical rig: 30 fps, normalised local rotations of every
 * rig joint. The inverse of MixamoBinding: at the file's own rest pose each bone gets a constant
 * correction that aligns the canonical bone direction with the real one, so a skeleton of other
 * proportions, a rest pose that is not an exact T-pose, a unit scale of 100 or a Z-up export all
 * give the same canonical motion. Only rotations are kept (the canonical hips stay at the
 * origin, as the clip format of docs/contract.md, "Clips" has it).
 */
import {
  AnimationMixer,
  LoopOnce,
  Matrix4,
  Quaternion,
  Vector3,
  type AnimationClip,
  type Object3D,
} from 'three';
import type { Rig } from '../rig/rig.ts';
import { findSkeleton, type SkeletonMatch } from '../three/boneNames.ts';
import { REQUIRED_BONES } from '../three/MixamoBinding.ts';
import { ImportError } from './fbxCheck.ts';

export type { SkeletonMatch };

/**
 * The file's skeleton on the rig (see three/boneNames.ts for the naming schemes), or an
 * ImportError naming what is missing.
 */
export function matchSkeleton(rig: Rig, root: Object3D): SkeletonMatch {
  const match = findSkeleton(rig.joints, root);
  if (!match) throw new ImportError('no Mixamo skeleton: no bone named Hips (with any prefix)');
  const missing = REQUIRED_BONES.filter((name) => !match.nodes[rig.index(name)]);
  if (missing.length)
    throw new ImportError(
      `the skeleton (${match.scheme} names, prefix '${match.prefix}') lacks the bones ${missing.join(', ')}: no arms to import`,
    );
  return match;
}

const _s = new Vector3();
const _p = new Vector3();

/** World rotation of a node without its scale (decompose handles scale 100 or 0.01). */
function worldRotation(node: Object3D, out: Quaternion): Quaternion {
  node.matrixWorld.decompose(_p, out, _s);
  return out;
}

function worldPosition(node: Object3D): Vector3 {
  return new Vector3().setFromMatrixPosition(node.matrixWorld);
}

/**
 * The rotation taking the file's body axes at rest (left, up, forward) onto the canonical
 * ones (+X, +Y, +Z): left from the right to the left upper arm, up from the hips to the neck.
 */
function bodyFrame(rig: Rig, nodes: (Object3D | undefined)[]): Quaternion {
  const at = (name: string) => worldPosition(nodes[rig.index(name)]!);
  const top = nodes[rig.index('Neck')] ?? nodes[rig.index('Spine2')] ?? nodes[rig.index('Spine')]!;
  const up = worldPosition(top).sub(at('Hips')).normalize();
  const left = at('LeftArm').sub(at('RightArm'));
  left.addScaledVector(up, -left.dot(up)).normalize();
  const forward = new Vector3().crossVectors(left, up);
  if (!(up.lengthSq() > 0.5 && left.lengthSq() > 0.5))
    throw new ImportError('the rest pose has no usable body axes (arms or spine collapsed)');
  const toFile = new Matrix4().makeBasis(left, up, forward);
  return new Quaternion().setFromRotationMatrix(toFile).invert();
}

export interface Retargeter {
  /** Canonical local rotations [J * 4] ([w, x, y, z]) of the file's current pose. */
  sample(out: Float64Array): void;
}

/** Captures the file's rest pose (its current pose); call before any animation plays. */
export function createRetargeter(rig: Rig, root: Object3D, match: SkeletonMatch): Retargeter {
  root.updateMatrixWorld(true);
  const { nodes } = match;
  const frame = bodyFrame(rig, nodes);
  const J = rig.joints.length;
  // G_j = frame * W_j * C_j^-1 with C_j = A_j^-1 * frame * W_j(rest), A_j the rest alignment.
  const inverseCorrection = nodes.map((node, j) => {
    if (!node) return null;
    const rest = frame.clone().multiply(worldRotation(node, new Quaternion()));
    const child = rig.parents.findIndex(
      (p, k) => p === j && nodes[k] !== undefined && !rig.joints[k].includes('Thumb'),
    );
    const correction = rest.clone();
    if (child >= 0) {
      const real = worldPosition(nodes[child]!).sub(worldPosition(node)).applyQuaternion(frame);
      const canonical = new Vector3().fromArray(rig.offsets, child * 3).normalize();
      if (real.lengthSq() > 1e-12) {
        const align = new Quaternion().setFromUnitVectors(canonical, real.normalize());
        correction.premultiply(align.invert());
      }
    }
    return correction.invert();
  });
  const global = Array.from({ length: J }, () => new Quaternion());
  const local = new Quaternion();
  const parentInverse = new Quaternion();
  return {
    sample(out: Float64Array) {
      root.updateMatrixWorld(true);
      for (let j = 0; j < J; j++) {
        const p = rig.parents[j];
        const node = nodes[j];
        const g = global[j];
        if (node) {
          worldRotation(node, g).premultiply(frame).multiply(inverseCorrection[j]!);
          if (p < 0) local.copy(g);
          else local.copy(parentInverse.copy(global[p]).invert()).multiply(g);
        } else {
          // A joint the file lacks keeps the rig's neutral pose under its parent.
          local.set(
            rig.neutral[j * 4 + 1],
            rig.neutral[j * 4 + 2],
            rig.neutral[j * 4 + 3],
            rig.neutral[j * 4],
          );
          if (p < 0) g.copy(local);
          else g.copy(global[p]).multiply(local);
        }
        local.normalize();
        const sign = local.w < 0 ? -1 : 1;
        out[j * 4] = sign * local.w;
        out[j * 4 + 1] = sign * local.x;
        out[j * 4 + 2] = sign * local.y;
        out[j * 4 + 3] = sign * local.z;
      }
    },
  };
}

/** How many tracks of the clip animate a matched joint. */
export function tracksOnSkeleton(clip: AnimationClip, match: SkeletonMatch): number {
  const names = new Set(match.nodes.filter(Boolean).map((n) => n!.name));
  return clip.tracks.filter((t) => names.has(t.name.slice(0, t.name.lastIndexOf('.')))).length;
}

/**
 * The animation a file is about: the one animating most matched joints, the longest on a tie
 * (Mixamo's files with a skin also carry an empty "Take 001").
 */
/** An animation shorter than this is a pose or an empty take, not a motion to choose among. */
const MIN_ANIMATION_S = 0.1;

/** A take's name as a user picks it: Mixamo's FBX takes repeat per armature ("Armature|mixamo.com"). */
export const animationName = (clip: AnimationClip) => clip.name.split('|').pop() || clip.name;

/**
 * The animation to import: the one named `name` where given; otherwise the file's only motion
 * (the take that moves most of the skeleton's bones, the longest of equals). A file with several
 * different motions (a character file's agree, idle, run, walk) is refused with their names:
 * which one is the gesture is the user's to say.
 */
export function mainAnimation(
  clips: AnimationClip[],
  match: SkeletonMatch,
  name?: string,
): AnimationClip {
  const moving = clips.filter(
    (c) => c.duration >= MIN_ANIMATION_S && tracksOnSkeleton(c, match) > 0,
  );
  const names = [...new Set(moving.map(animationName))];
  if (name !== undefined) {
    const chosen = moving.filter((c) => animationName(c) === name || c.name === name);
    if (chosen.length === 0)
      throw new ImportError(
        `no animation named '${name}'; the file's animations are ${names.join(', ') || 'none'}`,
      );
    clips = chosen;
  } else if (names.length > 1)
    throw new ImportError(
      `the file holds ${names.length} animations (${names.join(', ')}): choose one with --animation NAME`,
    );
  let best: AnimationClip | null = null;
  let bestTracks = 0;
  for (const clip of clips) {
    const n = tracksOnSkeleton(clip, match);
    if (n > bestTracks || (n === bestTracks && best && clip.duration > best.duration))
      [best, bestTracks] = [clip, n];
  }
  if (!best || bestTracks === 0 || !(best.duration > 0))
    throw new ImportError(
      clips.length === 0
        ? 'the file holds no animation'
        : `none of its ${clips.length} animation(s) moves the skeleton's bones`,
    );
  return best;
}

/** Longer animations are refused: no gesture lasts this long, and a corrupt key time can. */
export const MAX_DURATION_S = 120;

/** Samples `clip` at the rig's frame rate from 0 to its duration, inclusive. */
export function sampleAnimation(
  rig: Rig,
  root: Object3D,
  match: SkeletonMatch,
  clip: AnimationClip,
): Float64Array[] {
  if (!(clip.duration <= MAX_DURATION_S))
    throw new ImportError(
      `the animation '${clip.name}' lasts ${clip.duration.toPrecision(3)} s; a gesture takes well under ${MAX_DURATION_S} s (corrupt key times?)`,
    );
  const retarget = createRetargeter(rig, root, match);
  const mixer = new AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const count = Math.floor(clip.duration * rig.fps + 1e-6) + 1;
  const frames: Float64Array[] = [];
  for (let k = 0; k < count; k++) {
    mixer.setTime(Math.min(k / rig.fps, clip.duration));
    const pose = new Float64Array(rig.joints.length * 4);
    retarget.sample(pose);
    if (!pose.every(Number.isFinite))
      throw new ImportError(
        `the animation '${clip.name}' holds non-finite values at ${(k / rig.fps).toFixed(3)} s`,
      );
    frames.push(pose);
  }
  mixer.stopAllAction();
  mixer.uncacheRoot(root);
  return frames;
}
