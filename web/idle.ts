/**
 * The idle the demo's characters play between gestures, as canonical poses at 30 fps: a small
 * procedural breathing idle around the agent's rest pose, or a Mixamo idle clip (FBX or GLB)
 * read onto the canonical rig by the importer's loader and retargeter, so it plays on any
 * character (characters.ts turns it into each character's AnimationClip).
 */
import { ImportError } from '../src/import/fbxCheck.ts';
import { loadAnimatedFile } from '../src/import/loadFile.ts';
import { mainAnimation, matchSkeleton, sampleAnimation } from '../src/import/retarget.ts';
import type { Rig } from '../src/rig/rig.ts';
import { breathingIdle } from '../src/three/breathingIdle.ts';

export interface IdleMotion {
  name: string;
  /** Canonical local poses [J * 4] at the rig's frame rate, hips included. */
  poses: Float64Array[];
}

export function proceduralIdle(rig: Rig, restPose: ArrayLike<number>): IdleMotion {
  return { name: 'breathing (procedural)', poses: breathingIdle(rig, restPose) };
}

/** A Mixamo idle file's main animation on the canonical rig; the error says why a file is unusable. */
export async function idleFromFile(rig: Rig, bytes: Uint8Array, name: string): Promise<IdleMotion> {
  try {
    const file = await loadAnimatedFile(bytes);
    const match = matchSkeleton(rig, file.root);
    const poses = sampleAnimation(rig, file.root, match, mainAnimation(file.animations, match));
    if (poses.length < 2) throw new ImportError('the animation is a single frame');
    return { name, poses };
  } catch (e) {
    throw new Error(`${name} cannot be played as an idle: ${(e as Error).message}`);
  }
}

export async function fetchIdle(rig: Rig, url: string): Promise<IdleMotion> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`cannot load the idle ${url}: HTTP ${res.status}`);
  const name = new URL(url, location.href).pathname.split('/').pop() || url;
  return idleFromFile(rig, new Uint8Array(await res.arrayBuffer()), name);
}
