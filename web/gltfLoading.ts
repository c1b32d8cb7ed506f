/// <reference types="vite/client" />
/**
 * Reads a glTF character with the decoders its compression needs, three.js's own:
 * MeshoptDecoder (EXT_meshopt_compression, KHR_meshopt_compression), DRACOLoader
 * (KHR_draco_mesh_compression) and KTX2Loader (KHR_texture_basisu, set to the renderer's GPU
 * formats). Each is imported only when a file uses it, so the page's first load carries none.
 * Their decoder files come from three's addons (libs/draco/gltf, libs/basis), carried into the build
 * by Vite and served by the app: nothing is fetched from elsewhere. WebP and AVIF textures are the
 * browser's to decode. A file whose compression cannot be decoded gets an error naming the
 * extension.
 */
import { LoadingManager, type Object3D, type WebGLRenderer } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import type { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import type { KTX2Loader } from 'three/addons/loaders/KTX2Loader.js';
import dracoWrapperUrl from 'three/addons/libs/draco/gltf/draco_wasm_wrapper.js?url';
import dracoWasmUrl from 'three/addons/libs/draco/gltf/draco_decoder.wasm?url';
import basisJsUrl from 'three/addons/libs/basis/basis_transcoder.js?url';
import basisWasmUrl from 'three/addons/libs/basis/basis_transcoder.wasm?url';

const MESHOPT = ['EXT_meshopt_compression', 'KHR_meshopt_compression'];
const DRACO = 'KHR_draco_mesh_compression';
const BASISU = 'KHR_texture_basisu';
/** Extensions whose data is compressed: named when a file using them cannot be read. */
const COMPRESSION = [...MESHOPT, DRACO, BASISU, 'EXT_texture_webp', 'EXT_texture_avif'];

/** Every extension three.js's GLTFLoader reads (its EXTENSIONS table, r187). */
const READ = new Set([
  ...COMPRESSION,
  'KHR_binary_glTF',
  'KHR_lights_punctual',
  'KHR_materials_clearcoat',
  'KHR_materials_diffuse_roughness',
  'KHR_materials_dispersion',
  'KHR_materials_ior',
  'KHR_materials_sheen',
  'KHR_materials_specular',
  'KHR_materials_transmission',
  'KHR_materials_iridescence',
  'KHR_materials_anisotropy',
  'KHR_materials_unlit',
  'KHR_materials_volume',
  'KHR_texture_transform',
  'KHR_mesh_quantization',
  'KHR_materials_emissive_strength',
  'EXT_materials_bump',
  'EXT_mesh_gpu_instancing',
]);

/** The decoder folder the loaders are given; the manager maps its files to the app's copies. */
const DECODERS = 'rlanimate-decoders/';
const DECODER_FILES: Record<string, string> = {
  'draco_wasm_wrapper.js': dracoWrapperUrl,
  'draco_decoder.wasm': dracoWasmUrl,
  'basis_transcoder.js': basisJsUrl,
  'basis_transcoder.wasm': basisWasmUrl,
};
const manager = new LoadingManager();
manager.setURLModifier((url) =>
  url.startsWith(DECODERS) ? (DECODER_FILES[url.slice(DECODERS.length)] ?? url) : url,
);

/** The glTF extensions a file uses and requires (empty where its JSON cannot be read). */
export interface GltfExtensions {
  used: string[];
  required: string[];
}

/** Reads the extension lists from a GLB's JSON chunk or a .gltf's JSON text. */
export function gltfExtensions(bytes: Uint8Array): GltfExtensions {
  let json: { extensionsUsed?: unknown; extensionsRequired?: unknown };
  try {
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const glb = bytes.byteLength >= 20 && view.getUint32(0, true) === 0x46546c67;
    const text = glb ? bytes.subarray(20, 20 + view.getUint32(12, true)) : bytes;
    json = JSON.parse(new TextDecoder().decode(text));
  } catch {
    return { used: [], required: [] };
  }
  const names = (list: unknown) =>
    Array.isArray(list) ? list.filter((n): n is string => typeof n === 'string') : [];
  return { used: names(json?.extensionsUsed), required: names(json?.extensionsRequired) };
}

let draco: Promise<DRACOLoader> | null = null;
let ktx2: { renderer: WebGLRenderer; loader: Promise<KTX2Loader> } | null = null;

/** One DRACOLoader for the page (its workers are kept between files). */
function dracoLoader(): Promise<DRACOLoader> {
  draco ??= import('three/addons/loaders/DRACOLoader.js').then(({ DRACOLoader }) =>
    new DRACOLoader(manager).setDecoderPath(DECODERS),
  );
  return draco;
}

/** One KTX2Loader per renderer, set to the GPU formats that renderer supports. */
function ktx2Loader(renderer: WebGLRenderer): Promise<KTX2Loader> {
  if (ktx2?.renderer !== renderer)
    ktx2 = {
      renderer,
      loader: import('three/addons/loaders/KTX2Loader.js').then(({ KTX2Loader }) =>
        new KTX2Loader(manager).setTranscoderPath(DECODERS).detectSupport(renderer),
      ),
    };
  return ktx2.loader;
}

/**
 * A GLTFLoader with the decoders `extensions` call for. Throws, naming the extension, where a
 * file requires one three.js cannot read, or basisu textures and no `renderer` is given.
 */
export async function gltfLoaderFor(
  extensions: GltfExtensions,
  renderer?: WebGLRenderer,
): Promise<GLTFLoader> {
  const unread = extensions.required.filter((e) => !READ.has(e));
  if (unread.length)
    throw new Error(
      `it requires the glTF extension${unread.length > 1 ? 's' : ''} ${unread.join(', ')}, ` +
        "which three.js's GLTFLoader cannot read",
    );
  const uses = (name: string) => extensions.used.includes(name);
  const loader = new GLTFLoader();
  if (MESHOPT.some(uses)) {
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    loader.setMeshoptDecoder(MeshoptDecoder);
  }
  if (uses(DRACO)) loader.setDRACOLoader(await dracoLoader());
  if (uses(BASISU)) {
    if (!renderer)
      throw new Error(
        `its textures use ${BASISU}, which needs the page's WebGL renderer to pick a GPU format`,
      );
    loader.setKTX2Loader(await ktx2Loader(renderer));
  }
  return loader;
}

/**
 * The scene of a glTF file (GLB or .gltf), read with the decoders it needs. Errors name the
 * compression extensions the file uses where reading it failed.
 */
export async function parseGltf(data: ArrayBuffer, renderer?: WebGLRenderer): Promise<Object3D> {
  const extensions = gltfExtensions(new Uint8Array(data));
  const loader = await gltfLoaderFor(extensions, renderer);
  try {
    return (await loader.parseAsync(data, '')).scene;
  } catch (e) {
    const compressed = extensions.used.filter((x) => COMPRESSION.includes(x));
    const message = e instanceof Error ? e.message : String(e);
    if (!compressed.length) throw e;
    throw new Error(`its ${compressed.join(' and ')} data could not be decoded (${message})`);
  }
}
