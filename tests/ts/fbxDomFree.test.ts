/**
 * FBX files that hold a camera, a light and texture references (embedded image data and external
 * file names), as Blender exports them, import in Node without the DOM and without shims. The
 * binary case is built from a real Mixamo clip: its node tree is read, the scene objects added
 * and wired with connections, and the tree written back.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { FBXLoader } from 'three/examples/jsm/loaders/FBXLoader.js';
import { describe, expect, it } from 'vitest';
import {
  childrenNamed,
  fbxProperty as prop,
  readFbxNodes,
  writeFbxNodes,
  type FbxNode,
  type FbxProperty,
} from '../../src/import/fbxNodes.ts';
import { domFreeAsciiFbx, domFreeBinaryFbx } from '../../src/import/fbxDomFree.ts';
import { importFile } from '../../src/import/importFile.ts';
import { loadAnimatedFile } from '../../src/import/loadFile.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { clipsMissing, fileMissing, mixamo } from '../support/mixamoData.ts';
import { describeNeeding } from '../support/skips.ts';

const source = join(mixamo, 'point', 'pointing-b3654212.fbx');
const sourceMissing = clipsMissing ?? fileMissing(source);

const node = (name: string, properties: FbxProperty[], children: FbxNode[] = []): FbxNode => ({
  name,
  properties,
  children,
  nullTerminated: children.length > 0 || properties.length === 0,
  nameOffset: -1,
});
const object = (id: number, name: string, cls: string, type: string, children: FbxNode[]) =>
  node(
    cls,
    [prop.int64(id), prop.string(`${name}\0\x01${cls}`), prop.string(type)],
    [node('Version', [prop.int32(232)]), ...children],
  );
const p70 = (...rows: FbxProperty[][]) =>
  node(
    'Properties70',
    [],
    rows.map((r) => node('P', r)),
  );
const double = (name: string, v: number) => [
  prop.string(name),
  prop.string('double'),
  prop.string('Number'),
  prop.string(''),
  prop.double(v),
];
const link = (child: number, parent: number) =>
  node('C', [prop.string('OO'), prop.int64(child), prop.int64(parent)]);
// A PNG's signature and the start of its header: enough for FBXLoader to take it for an image.
const PNG = Uint8Array.from([137, 80, 78, 71, 13, 10, 26, 10, 0, 0, 0, 13, 73, 72, 68, 82]);

/** The file with two cameras (one without AspectWidth), a light and two textures added. */
function withSceneObjects(bytes: Uint8Array): Uint8Array {
  const doc = readFbxNodes(bytes);
  const objects = doc.nodes.find((n) => n.name === 'Objects')!;
  const connections = doc.nodes.find((n) => n.name === 'Connections')!;
  const id = (k: number) => 7_000_000_000 + k;
  const camera = (k: number, aspect: boolean) => [
    object(id(k), `Camera${k}`, 'Model', 'Camera', []),
    object(id(k + 1), `Camera${k}`, 'NodeAttribute', 'Camera', [
      p70(double('FieldOfView', 40), ...(aspect ? [double('AspectWidth', 1920)] : [])),
      ...(aspect ? [] : [node('TypeFlags', [prop.string('Camera')])]),
    ]),
  ];
  const video = (k: number, file: string, content: boolean) =>
    object(id(k), file, 'Video', 'Clip', [
      node('Type', [prop.string('Clip')]),
      node('Filename', [prop.string(`C:\\textures\\${file}`)]),
      node('RelativeFilename', [prop.string(`textures\\${file}`)]),
      ...(content ? [node('Content', [prop.raw(PNG)])] : []),
    ]);
  const texture = (k: number, file: string) =>
    object(id(k), file, 'Texture', '', [
      node('Type', [prop.string('TextureVideoClip')]),
      node('FileName', [prop.string(`C:\\textures\\${file}`)]),
      node('RelativeFilename', [prop.string(`textures\\${file}`)]),
    ]);
  // The null record closing Objects stays last: the writer adds it after the children.
  objects.children.push(
    ...camera(10, true),
    ...camera(20, false),
    object(id(30), 'Light', 'Model', 'Light', []),
    object(id(31), 'Light', 'NodeAttribute', 'Light', [
      p70([
        prop.string('Intensity'),
        prop.string('Number'),
        prop.string(''),
        prop.string('A'),
        prop.double(100),
      ]),
    ]),
    video(40, 'skin.png', true),
    texture(41, 'skin.png'),
    video(50, 'eyes.tga', false),
    texture(51, 'eyes.tga'),
  );
  connections.children.push(
    link(id(10), 0),
    link(id(11), id(10)),
    link(id(20), 0),
    link(id(21), id(20)),
    link(id(30), 0),
    link(id(31), id(30)),
    link(id(40), id(41)),
    link(id(50), id(51)),
  );
  return writeFbxNodes(doc);
}

describeNeeding(sourceMissing, 'binary FBX with scene objects', () => {
  const original = existsSync(source) ? new Uint8Array(readFileSync(source)) : new Uint8Array();

  it('the node reader and writer give an unchanged file back byte for byte', () => {
    const copy = writeFbxNodes(readFbxNodes(original));
    expect(Buffer.from(copy).equals(Buffer.from(original))).toBe(true);
  });

  it('the built file holds what needs a DOM: FBXLoader alone reaches for it', () => {
    const built = withSceneObjects(original);
    const objects = readFbxNodes(built).nodes.find((n) => n.name === 'Objects')!;
    expect(childrenNamed(objects, 'Video').map((v) => childrenNamed(v, 'Content').length)).toEqual([
      1, 0,
    ]);
    const buffer = built.buffer.slice(built.byteOffset, built.byteOffset + built.byteLength);
    expect(() => new FBXLoader().parse(buffer as ArrayBuffer, '')).toThrow(
      /(window|document) is not defined/,
    );
  });

  it('imports in Node with the clip of the original, and defines no DOM globals', async () => {
    const built = withSceneObjects(original);
    const clean = domFreeBinaryFbx(built);
    expect(clean.length).toBe(built.length);
    const doc = readFbxNodes(clean);
    const objects = doc.nodes.find((n) => n.name === 'Objects')!;
    expect(childrenNamed(objects, 'Video').flatMap((v) => childrenNamed(v, 'Content'))).toEqual([]);
    const plain = await importFile(rig, original, 'point/pointing-b3654212.fbx');
    const scene = await importFile(rig, built, 'point/pointing-b3654212.fbx');
    expect(scene.clip.rotations).toEqual(plain.clip.rotations);
    expect(scene.clip.label).toEqual(plain.clip.label);
    const loaded = await loadAnimatedFile(built);
    const names = new Map<string, string>();
    loaded.root.traverse((o) => names.set(o.name, o.type));
    expect([names.get('Camera10'), names.get('Camera20'), names.get('Light')]).toEqual([
      'Group',
      'Group',
      'PointLight',
    ]);
    expect((globalThis as { window?: unknown }).window).toBeUndefined();
    expect((globalThis as { document?: unknown }).document).toBeUndefined();
  }, 60_000);
});

describe('ASCII FBX with a camera', () => {
  const text = [
    '; FBX 7.4.0 project file',
    'FBXHeaderExtension:  {',
    '\tFBXHeaderVersion: 1003',
    '\tFBXVersion: 7400',
    '}',
    'Objects:  {',
    '\tNodeAttribute: 1001, "NodeAttribute::Camera", "Camera" {',
    '\t\tTypeFlags: "Camera"',
    '\t\tProperties70:  {',
    '\t\t\tP: "FieldOfView", "FieldOfView", "", "A",40',
    '\t\t}',
    '\t}',
    '\tModel: 1002, "Model::Camera", "Camera" {',
    '\t\tVersion: 232',
    '\t}',
    '}',
    'Connections:  {',
    '\tC: "OO",1002,0',
    '\tC: "OO",1001,1002',
    '}',
    '',
  ].join('\n');
  const bytes = new TextEncoder().encode(text);

  it('FBXLoader alone reaches for window; the importer loads it as a plain group', async () => {
    expect(() => new FBXLoader().parse(bytes.slice().buffer, '')).toThrow(/window is not defined/);
    const renamed = new TextDecoder().decode(domFreeAsciiFbx(bytes));
    expect(renamed).toContain('Model: 1002, "Model::Camera", "Null" {');
    expect(renamed).toContain('NodeAttribute: 1001, "NodeAttribute::Camera", "Camera" {');
    const loaded = await loadAnimatedFile(bytes);
    expect(loaded.root.getObjectByName('Camera')?.type).toBe('Group');
    expect((globalThis as { window?: unknown }).window).toBeUndefined();
  });
});
