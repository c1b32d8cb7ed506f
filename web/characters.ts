/**
 * Characters on the stage: the default mannequin or a loaded Mixamo file, each bound to the
 * canonical rig and to one agent of the pool. Converts world targets into the agent's frame.
 */
import { Box3, Group, Object3D, Vector3 } from 'three';
import { FBXLoader } from 'three/examples/jsm/loaders/FBXLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { Rig } from '../src/rig/rig.ts';
import { MixamoBinding } from '../src/three/MixamoBinding.ts';
import { createMannequin } from '../src/three/mannequin.ts';

export class Character {
  readonly binding: MixamoBinding;
  /** Hips at rest in the holder's frame, and the scale from that frame to the canonical rig. */
  private readonly hips = new Vector3();
  private readonly toRig: number;
  private readonly scratch = new Vector3();

  constructor(
    readonly rig: Rig,
    readonly holder: Group,
    readonly model: Object3D,
    readonly agentIndex: number,
    readonly label: string,
  ) {
    holder.add(model);
    holder.updateMatrixWorld(true);
    this.binding = new MixamoBinding(rig, model);
    this.binding.worldPosition('Hips', this.hips);
    holder.worldToLocal(this.hips);
    this.toRig = rig.rootHeight / Math.max(1e-3, this.hips.y);
  }

  /** A world point in the canonical root frame (metres of the canonical rig, hips at the origin). */
  toAgentFrame(world: Vector3): [number, number, number] {
    const p = this.holder
      .worldToLocal(this.scratch.copy(world))
      .sub(this.hips)
      .multiplyScalar(this.toRig);
    return [p.x, p.y, p.z];
  }

  update(pose: Float64Array): void {
    this.binding.update(pose);
  }
}

export function mannequinModel(rig: Rig, color?: number, opacity?: number): Object3D {
  return createMannequin(rig, { color, opacity });
}

/** Parses an FBX or GLB file into a model scaled to about 1.75 m; the error names the problem. */
export async function parseCharacter(data: ArrayBuffer, name: string): Promise<Object3D> {
  const lower = name.toLowerCase();
  let model: Object3D;
  try {
    if (lower.endsWith('.fbx')) model = new FBXLoader().parse(data, '');
    else if (lower.endsWith('.glb') || lower.endsWith('.gltf'))
      model = (await new GLTFLoader().parseAsync(data, '')).scene;
    else throw new Error('only .fbx, .glb and .gltf files can be loaded');
  } catch (e) {
    throw new Error(`${name} could not be read as a character: ${(e as Error).message}`);
  }
  let skinned = false;
  model.traverse((o) => (skinned ||= (o as { isSkinnedMesh?: boolean }).isSkinnedMesh === true));
  if (!skinned) throw new Error(`${name} has no skinned mesh: it is not a Mixamo character`);
  const size = new Box3().setFromObject(model).getSize(new Vector3());
  if (size.y > 0) model.scale.multiplyScalar(1.75 / size.y);
  return model;
}

export async function fetchCharacter(url: string): Promise<Object3D> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`cannot load ${url}: HTTP ${res.status}`);
  return parseCharacter(await res.arrayBuffer(), new URL(url, location.href).pathname);
}
