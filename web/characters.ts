/**
 * Characters on the stage: the default mannequin or a loaded Mixamo file, each bound to the
 * canonical rig, idling through its own AnimationMixer, and once the agent is loaded gesturing
 * over the idle through a GestureLayer. Converts world targets into the agent's frame.
 */
import {
  AnimationMixer,
  Box3,
  Group,
  Object3D,
  Vector3,
  type AnimationAction,
  type WebGLRenderer,
} from 'three';
import { FBXLoader } from 'three/examples/jsm/loaders/FBXLoader.js';
import {
  GestureLayer,
  MixamoBinding,
  createMannequin,
  glbProblem,
  poseClip,
  type GestureAgent,
  type Rig,
} from '../src/index.ts';
import { parseGltf } from './gltfLoading.ts';
import type { IdleMotion } from './idle.ts';

/** Seconds one idle fades into the next. */
const IDLE_FADE_S = 0.5;

export class Character {
  readonly binding: MixamoBinding;
  readonly mixer: AnimationMixer;
  layer: GestureLayer | null = null;
  idleName: string;
  private idle: AnimationAction;
  /** Hips at rest in the holder's frame, and the scale from that frame to the canonical rig. */
  private readonly hips = new Vector3();
  private readonly toRig: number;
  private readonly scratch = new Vector3();

  /**
   * Binds `model` (in its rest pose) and poses it in the idle's first frame before it joins
   * `holder`, so it is never drawn in its bind pose; a model that cannot be bound never joins.
   */
  constructor(
    readonly rig: Rig,
    readonly holder: Group,
    readonly model: Object3D,
    readonly agentIndex: number,
    readonly label: string,
    idle: IdleMotion,
  ) {
    this.binding = new MixamoBinding(rig, model);
    // The model has no parent yet: its world frame is the holder's frame once it is added.
    model.updateMatrixWorld(true);
    this.binding.worldPosition('Hips', this.hips);
    this.toRig = rig.rootHeight / Math.max(1e-3, this.hips.y);
    this.mixer = new AnimationMixer(model);
    this.idle = this.mixer.clipAction(this.clipOf(idle)).play();
    this.idleName = idle.name;
    this.mixer.update(0);
    holder.add(model);
  }

  /**
   * From now on the agent gestures over the idle; with `aimCorrection` (the pool's) its points
   * are finished on this character's own finger.
   */
  attach(agent: GestureAgent, aimCorrection: boolean): void {
    this.layer = new GestureLayer(
      this.binding,
      this.mixer,
      agent,
      aimCorrection ? { fingerAim: this.fromAgentFrame } : {},
    );
  }

  /** Fades into another idle. */
  setIdle(idle: IdleMotion): void {
    const next = this.mixer.clipAction(this.clipOf(idle));
    next.reset().play();
    this.idle.crossFadeTo(next, IDLE_FADE_S, false);
    this.idle = next;
    this.idleName = idle.name;
  }

  /** A world point in the canonical root frame (metres of the canonical rig, hips at the origin). */
  toAgentFrame(world: Vector3): [number, number, number] {
    const p = this.holder
      .worldToLocal(this.scratch.copy(world))
      .sub(this.hips)
      .multiplyScalar(this.toRig);
    return [p.x, p.y, p.z];
  }

  /** The inverse of toAgentFrame, into `out`; allocates nothing (it runs every frame of a point). */
  readonly fromAgentFrame = (target: ArrayLike<number>, out: Vector3): Vector3 =>
    this.holder.localToWorld(
      out.set(target[0], target[1], target[2]).divideScalar(this.toRig).add(this.hips),
    );

  /** Once a frame: the idle advances, and the agent's pose is laid over it where one is attached. */
  update(deltaSeconds: number): void {
    if (this.layer) this.layer.update(deltaSeconds);
    else this.mixer.update(deltaSeconds);
  }

  /** Takes the model out of the scene and frees its animations. */
  remove(): void {
    this.mixer.stopAllAction();
    this.mixer.uncacheRoot(this.model);
    this.holder.remove(this.model);
  }

  private clipOf(idle: IdleMotion) {
    return poseClip(this.binding, idle.poses, this.rig.fps, idle.name);
  }
}

/** A figure posed straight from canonical poses (a clip's reference beside the agent), no idle. */
export class Ghost {
  readonly binding: MixamoBinding;

  constructor(
    rig: Rig,
    readonly holder: Group,
    firstPose: Float64Array,
  ) {
    const model = createMannequin(rig, { color: 0x9fe0ff, opacity: 0.35 });
    this.binding = new MixamoBinding(rig, model);
    this.binding.update(firstPose);
    holder.add(model);
  }

  update(pose: Float64Array): void {
    this.binding.update(pose);
  }
}

export function mannequinModel(rig: Rig): Object3D {
  return createMannequin(rig);
}

/**
 * Parses an FBX or glTF file into a model scaled to about 1.75 m; the error names the problem.
 * A glTF's compression is decoded with three's own decoders (gltfLoading.ts); basisu textures
 * need the page's `renderer`.
 */
export async function parseCharacter(
  data: ArrayBuffer,
  name: string,
  renderer?: WebGLRenderer,
): Promise<Object3D> {
  const lower = name.toLowerCase();
  const glb = glbProblem(new Uint8Array(data));
  if (glb) throw new Error(`${name} could not be read as a character: ${glb}`);
  let model: Object3D;
  try {
    if (lower.endsWith('.fbx')) model = new FBXLoader().parse(data, '');
    else if (lower.endsWith('.glb') || lower.endsWith('.gltf'))
      model = await parseGltf(data, renderer);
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

export async function fetchCharacter(url: string, renderer?: WebGLRenderer): Promise<Object3D> {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`cannot load ${url}: HTTP ${res.status}`);
  return parseCharacter(await res.arrayBuffer(), new URL(url, location.href).pathname, renderer);
}
