/**
 * The characters the binding, pointing and waving tests run on (../shared/mixamo/characters, whose
 * LICENSES.md says what each is): Mixamo's X Bot and Y Bot, a Ready Player Me avatar, and a VRoid
 * avatar whose GLB is meshopt-compressed with WebP textures and whose fingers end at HandIndex3.
 * Read in Node, a GLB's meshes are decoded with three's MeshoptDecoder and its textures left out:
 * Node has no image decoder, and the skeleton is what the tests bind.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Object3D, Texture } from 'three';
import { MeshoptDecoder } from 'three/addons/libs/meshopt_decoder.module.js';
import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { fileMissing, mixamo } from './mixamoData.ts';

export const charactersDir = join(mixamo, 'characters');

export interface TestCharacter {
  /** What the character is, for a test's name. */
  name: string;
  file: string;
  path: string;
  /** Whether its index fingers end at HandIndex3. */
  noIndex4: boolean;
}

const character = (name: string, file: string, noIndex4 = false): TestCharacter => ({
  name,
  file,
  path: join(charactersDir, file),
  noIndex4,
});

export const TEST_CHARACTERS: TestCharacter[] = [
  character('X Bot', 'xbot-002f8d26.glb'),
  character('Y Bot', 'y-bot-6aa32108.fbx'),
  character('Ready Player Me', 'brunette-t-3ca13a1e.glb'),
  character('VRoid', 'vroid-8c4226b6.glb', true),
];

/** Why a test of the characters skips here, or null. */
export const charactersMissing =
  TEST_CHARACTERS.map((c) => fileMissing(c.path)).find((m) => m !== null) ?? null;

/** A file's bytes as an ArrayBuffer of their own. */
export function fileBuffer(path: string): ArrayBuffer {
  if (!existsSync(path)) throw new Error(`${path} is missing`);
  const b = readFileSync(path);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength) as ArrayBuffer;
}

/** Texture loading, every kind of it, answered with no texture. */
const NO_TEXTURE_PLUGINS = ['KHR_texture_basisu', 'EXT_texture_webp', 'EXT_texture_avif'];

/** A character file read in Node: FBX, or glTF with meshopt decoded and no textures. */
export async function readCharacterInNode(path: string): Promise<Object3D> {
  const data = fileBuffer(path);
  if (path.toLowerCase().endsWith('.fbx')) return new FBXLoader().parse(data, '');
  const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
  // A plugin of a built-in's name takes its place: these answer before any image is decoded,
  // with no texture, which GLTFLoader takes as it takes a texture that fails to load.
  const none = () => Promise.resolve(null) as unknown as Promise<Texture>;
  for (const name of NO_TEXTURE_PLUGINS) loader.register(() => ({ name, loadTexture: none }));
  return (await loader.parseAsync(data, '')).scene;
}
