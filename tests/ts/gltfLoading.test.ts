/**
 * The demo's glTF reading (web/gltfLoading.ts) in Node: the extensions a file names, the
 * decoders its loader is given for them, compressed characters (made here with glTF Transform
 * from the X Bot GLB) read and bound, and files whose compression cannot be decoded refused with
 * the extension named; and the guide's decoder set-up type-checks against three's types.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import ts from 'typescript';
import { describe, expect, it } from 'vitest';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { MixamoBinding } from '../../src/three/MixamoBinding.ts';
import { parseCharacter } from '../../web/characters.ts';
import { gltfExtensions, gltfLoaderFor } from '../../web/gltfLoading.ts';
import { TEST_CHARACTERS, charactersMissing } from '../support/characterFiles.ts';
import { breakMeshopt, compressGlb } from '../support/compressedGlb.ts';
import { repoRoot } from '../support/helpers.ts';
import { itNeeding } from '../support/skips.ts';

const encoder = new TextEncoder();

/** A GLB of `json` and no binary chunk. */
function glbOf(json: object): Uint8Array {
  let text = JSON.stringify(json);
  while (text.length % 4) text += ' ';
  const body = encoder.encode(text);
  const out = new Uint8Array(20 + body.length);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true);
  view.setUint32(4, 2, true);
  view.setUint32(8, out.length, true);
  view.setUint32(12, body.length, true);
  view.setUint32(16, 0x4e4f534a, true);
  out.set(body, 20);
  return out;
}

const asBuffer = (bytes: Uint8Array) =>
  bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;

/** `glb` (a GLB) with its JSON chunk rewritten by `edit`, its binary chunk kept. */
function withJson(glb: Uint8Array, edit: (json: any) => void): Uint8Array {
  const view = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const length = view.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + length)));
  edit(json);
  const head = glbOf(json);
  const rest = glb.subarray(20 + length);
  const out = new Uint8Array(head.length + rest.length);
  out.set(head);
  out.set(rest, head.length);
  new DataView(out.buffer).setUint32(8, out.length, true);
  return out;
}

describe('the extensions a glTF file names', () => {
  it('reads them from a GLB and from a .gltf, and none from bytes that are neither', () => {
    const json = {
      asset: { version: '2.0' },
      extensionsUsed: ['A', 'B'],
      extensionsRequired: ['B'],
    };
    expect(gltfExtensions(glbOf(json))).toEqual({ used: ['A', 'B'], required: ['B'] });
    expect(gltfExtensions(encoder.encode(JSON.stringify(json)))).toEqual({
      used: ['A', 'B'],
      required: ['B'],
    });
    expect(gltfExtensions(encoder.encode('not json'))).toEqual({ used: [], required: [] });
    expect(gltfExtensions(glbOf({ extensionsUsed: [3, 'C'] }))).toEqual({
      used: ['C'],
      required: [],
    });
  });

  it('gives the loader only the decoders a file names', async () => {
    const plain = await gltfLoaderFor({ used: [], required: [] });
    expect(plain.meshoptDecoder).toBeNull();
    expect(plain.dracoLoader).toBeNull();
    const both = await gltfLoaderFor({
      used: ['EXT_meshopt_compression', 'KHR_draco_mesh_compression'],
      required: [],
    });
    expect(both.meshoptDecoder).not.toBeNull();
    expect(both.dracoLoader).not.toBeNull();
  });

  it('refuses, naming the extension, what it cannot decode', async () => {
    await expect(
      gltfLoaderFor({ used: ['KHR_texture_basisu'], required: ['KHR_texture_basisu'] }),
    ).rejects.toThrow(/KHR_texture_basisu, which needs the page's WebGL renderer/);
    await expect(
      gltfLoaderFor({ used: ['EXT_unknown_compression'], required: ['EXT_unknown_compression'] }),
    ).rejects.toThrow(/requires the glTF extension EXT_unknown_compression, which three\.js/);
  });
});

describe("the guide's decoder set-up", () => {
  it('type-checks against three’s types', () => {
    const doc = readFileSync(join(repoRoot, 'docs/embedding.md'), 'utf8');
    const blocks = [...doc.matchAll(/^```ts three\n([\s\S]*?)^```\s*$/gm)].map((m) => m[1]);
    expect(blocks).toHaveLength(1);
    const code = `import type { WebGLRenderer } from 'three';\ndeclare const renderer: WebGLRenderer;\n${blocks[0]}\nexport { character };\n`;
    for (const name of ['MeshoptDecoder', 'DRACOLoader', 'KTX2Loader', 'detectSupport(renderer)'])
      expect(code).toContain(name);
    const path = join(repoRoot, 'tests/ts/decoders-example.ts');
    const options: ts.CompilerOptions = {
      target: ts.ScriptTarget.ES2022,
      module: ts.ModuleKind.ESNext,
      moduleResolution: ts.ModuleResolutionKind.Bundler,
      lib: ['lib.es2022.d.ts', 'lib.dom.d.ts'],
      strict: true,
      noEmit: true,
      skipLibCheck: true,
      types: [],
    };
    const host = ts.createCompilerHost(options);
    const { getSourceFile, fileExists, readFile } = host;
    host.getSourceFile = (name, language, ...rest) =>
      name === path
        ? ts.createSourceFile(name, code, language)
        : getSourceFile.call(host, name, language, ...rest);
    host.fileExists = (name) => name === path || fileExists.call(host, name);
    host.readFile = (name) => (name === path ? code : readFile.call(host, name));
    const program = ts.createProgram([path], options, host);
    const sf = program.getSourceFile(path)!;
    const problems = [
      ...program.getSyntacticDiagnostics(sf),
      ...program.getSemanticDiagnostics(sf),
    ];
    expect(problems.map((d) => ts.flattenDiagnosticMessageText(d.messageText, '\n'))).toEqual([]);
  }, 60_000);
});

describe('compressed characters, made from the X Bot GLB', () => {
  const xbot = () => readFileSync(TEST_CHARACTERS[0].path);

  itNeeding(
    charactersMissing,
    'a meshopt-compressed copy reads and binds',
    async () => {
      const glb = await compressGlb(xbot(), 'meshopt');
      expect(gltfExtensions(glb).used).toContain('EXT_meshopt_compression');
      const model = await parseCharacter(asBuffer(glb), 'xbot-meshopt.glb');
      const binding = new MixamoBinding(rig, model);
      expect(binding.missing).not.toContain('RightHandIndex4');
    },
    60_000,
  );

  itNeeding(
    charactersMissing,
    'a file whose meshopt data is broken is refused, naming EXT_meshopt_compression',
    async () => {
      const broken = breakMeshopt(await compressGlb(xbot(), 'meshopt'));
      await expect(parseCharacter(asBuffer(broken), 'broken.glb')).rejects.toThrow(
        /^broken\.glb could not be read as a character: its EXT_meshopt_compression data could not be decoded \(.+\)$/,
      );
    },
    60_000,
  );

  itNeeding(
    charactersMissing,
    'a file that requires an extension three.js cannot read is refused, naming it',
    async () => {
      const glb = withJson(xbot(), (json) => {
        json.extensionsUsed = ['EXT_future_compression'];
        json.extensionsRequired = ['EXT_future_compression'];
      });
      await expect(parseCharacter(asBuffer(glb), 'future.glb')).rejects.toThrow(
        /^future\.glb could not be read as a character: it requires the glTF extension EXT_future_compression/,
      );
    },
  );
});
