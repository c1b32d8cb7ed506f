/**
 * The idle the demo's characters play between gestures, as canonical poses at 30 fps: a small
 * procedural breathing idle around the agent's rest pose, or a Mixamo idle clip (FBX or GLB)
 * read onto the canonical rig by importIdle, so it plays on any character (characters.ts turns
 * it into each character's AnimationClip).
 */
import { breathingIdle, importIdle, type Rig } from '../src/index.ts';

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
    return { name, poses: await importIdle(rig, bytes) };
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
