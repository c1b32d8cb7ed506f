/**
 * A file's main animation sampled onto the canonical rig: parsed by three.js's loaders, its
 * skeleton matched, its longest moving take sampled at the rig's frame rate. What importFile
 * labels as a clip, and what importIdle plays as an idle.
 */
import type { Rig } from '../rig/rig.ts';
import { ImportError, type FileKind } from './fbxCheck.ts';
import { loadAnimatedFile, silenceLoaderWarnings } from './loadFile.ts';
import { mainAnimation, matchSkeleton, sampleAnimation, type SkeletonMatch } from './retarget.ts';

export interface SampledFile {
  kind: FileKind;
  match: SkeletonMatch;
  /** The name of the animation sampled. */
  animation: string;
  /** Local poses [J * 4] at the rig's frame rate, hips included. */
  frames: Float64Array[];
}

/** Samples `animation` (the main one when omitted); a file it cannot use is an ImportError. */
export async function sampleFile(
  rig: Rig,
  bytes: Uint8Array,
  animation?: string,
): Promise<SampledFile> {
  const file = await loadAnimatedFile(bytes);
  const match = matchSkeleton(rig, file.root);
  const take = mainAnimation(file.animations, match, animation);
  const quiet = silenceLoaderWarnings(); // the mixer warns about tracks on unmatched nodes
  try {
    const frames = sampleAnimation(rig, file.root, match, take);
    return { kind: file.kind, match, animation: take.name, frames };
  } finally {
    quiet.restore();
  }
}

/**
 * A Mixamo idle file (FBX or glTF/GLB) as canonical local poses [J * 4] at the rig's frame
 * rate, hips included, untrimmed and unlabelled: for poseClip, so that one idle plays on any
 * bound character. A file it cannot use, or a single frame, rejects with an ImportError.
 */
export async function importIdle(rig: Rig, bytes: Uint8Array): Promise<Float64Array[]> {
  const { frames } = await sampleFile(rig, bytes);
  if (frames.length < 2) throw new ImportError('the animation is a single frame');
  return frames;
}
