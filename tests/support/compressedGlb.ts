/**
 * Compressed copies of a GLB, made at test time with glTF Transform as an avatar service or an
 * optimiser makes them: meshes Draco- or meshopt-compressed, or a KHR_texture_basisu (KTX2)
 * texture on every material. Written to a temporary folder, never into the repository.
 */
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Logger, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS, KHRTextureBasisu } from '@gltf-transform/extensions';
import { draco, meshopt } from '@gltf-transform/functions';
import draco3d from 'draco3dgltf';
import { MeshoptDecoder, MeshoptEncoder } from 'meshoptimizer';
import {
  KHR_DF_CHANNEL_RGBSDA_ALPHA,
  KHR_DF_PRIMARIES_BT709,
  KHR_DF_TRANSFER_SRGB,
  VK_FORMAT_R8G8B8A8_SRGB,
  createDefaultContainer,
  write,
} from 'ktx-parse';

export type Compression = 'draco' | 'meshopt' | 'ktx2';

async function io(): Promise<NodeIO> {
  await Promise.all([MeshoptEncoder.ready, MeshoptDecoder.ready]);
  return new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({
    'draco3d.encoder': await draco3d.createEncoderModule(),
    'draco3d.decoder': await draco3d.createDecoderModule(),
    'meshopt.encoder': MeshoptEncoder,
    'meshopt.decoder': MeshoptDecoder,
  });
}

/**
 * A 4x4 KTX2 image of plain sRGB RGBA pixels: a valid KTX2 container for KTX2Loader (which reads
 * raw formats without the Basis transcoder); a Basis-supercompressed one needs an encoder that is
 * not at hand here.
 */
function ktx2Image(): Uint8Array {
  const c = createDefaultContainer();
  c.vkFormat = VK_FORMAT_R8G8B8A8_SRGB;
  c.typeSize = 1;
  c.pixelWidth = 4;
  c.pixelHeight = 4;
  c.pixelDepth = 0;
  c.levelCount = 1;
  const pixels = new Uint8Array(4 * 4 * 4).fill(200);
  c.levels = [{ levelData: pixels, uncompressedByteLength: pixels.byteLength }];
  const df = c.dataFormatDescriptor[0];
  df.colorPrimaries = KHR_DF_PRIMARIES_BT709;
  df.transferFunction = KHR_DF_TRANSFER_SRGB;
  df.texelBlockDimension = [0, 0, 0, 0];
  df.bytesPlane = [4, 0, 0, 0, 0, 0, 0, 0];
  df.samples = [0, 1, 2, KHR_DF_CHANNEL_RGBSDA_ALPHA].map((channel, k) => ({
    bitOffset: k * 8,
    bitLength: 7,
    channelType: channel,
    samplePosition: [0, 0, 0, 0],
    sampleLower: 0,
    sampleUpper: 255,
  }));
  return write(c);
}

/** `glb` compressed as `how`. */
export async function compressGlb(glb: Uint8Array, how: Compression): Promise<Uint8Array> {
  const nodeIO = await io();
  const doc = await nodeIO.readBinary(glb);
  doc.setLogger(new Logger(Logger.Verbosity.WARN));
  if (how === 'draco') await doc.transform(draco());
  else if (how === 'meshopt') await doc.transform(meshopt({ encoder: MeshoptEncoder }));
  else {
    doc.createExtension(KHRTextureBasisu).setRequired(true);
    const texture = doc.createTexture('ktx2').setMimeType('image/ktx2').setImage(ktx2Image());
    for (const m of doc.getRoot().listMaterials()) m.setBaseColorTexture(texture);
  }
  return nodeIO.writeBinary(doc);
}

/**
 * `glb` (meshopt-compressed) with the data of its compressed buffer views overwritten: the decoder
 * reads headers it does not know (each view's first byte names its mode and version).
 */
export function breakMeshopt(glb: Uint8Array): Uint8Array {
  const out = Uint8Array.from(glb);
  const view = new DataView(out.buffer);
  const jsonLength = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(out.subarray(20, 20 + jsonLength)));
  const bin = 20 + jsonLength + 8;
  for (const bv of json.bufferViews) {
    const ext = bv.extensions?.EXT_meshopt_compression;
    if (ext)
      out.fill(0xff, bin + (ext.byteOffset ?? 0), bin + (ext.byteOffset ?? 0) + ext.byteLength);
  }
  return out;
}

/** A fresh temporary folder for a test's files. */
export function scratchDir(): string {
  return mkdtempSync(join(tmpdir(), 'rlanimate-compressed-'));
}

/** Writes `glb` compressed as `how` into `dir`, returning its path. */
export async function writeCompressed(
  glb: Uint8Array,
  how: Compression,
  dir: string,
  name: string,
): Promise<string> {
  const path = join(dir, `${name}-${how}.glb`);
  writeFileSync(path, await compressGlb(glb, how));
  return path;
}
