/**
 * A structural check of binary FBX before three.js's FBXLoader sees it. The loader trusts the
 * file's offsets and array lengths, so a truncated or corrupt file makes it throw from deep
 * inside (or allocate gigabytes); walking the node records first turns those cases into one
 * message that says what is wrong and where. The layout is the one FBXLoader's BinaryParser reads.
 */
import { unzlibSync } from 'fflate';

export class ImportError extends Error {
  override name = 'ImportError';
}

const MAGIC = 'Kaydara FBX Binary  \0';
const HEADER_SIZE = 27;
const ELEMENT_SIZE: Record<string, number> = { f: 4, d: 8, l: 8, i: 4, b: 1 };
const SCALAR_SIZE: Record<string, number> = { Y: 2, C: 1, I: 4, F: 4, D: 8, L: 8 };
const MAX_DEPTH = 64;
// No Mixamo file holds an array near this (the largest mesh arrays are a few MB).
const MAX_ARRAY_BYTES = 256 * 1024 * 1024;

export type FileKind = 'fbx-binary' | 'fbx-ascii' | 'glb' | 'gltf';

/** What kind of file the bytes are, by their first bytes, or an ImportError. */
export function sniffFormat(bytes: Uint8Array): FileKind {
  if (bytes.length === 0) throw new ImportError('the file is empty');
  const head = new TextDecoder('latin1').decode(bytes.subarray(0, Math.min(bytes.length, 64)));
  if (head.startsWith(MAGIC.slice(0, 18))) return 'fbx-binary';
  if (head.startsWith('glTF')) return 'glb';
  if (/^\s*;\s*FBX/.test(head)) return 'fbx-ascii';
  if (/^\s*\{/.test(head)) return 'gltf';
  throw new ImportError('not an FBX or glTF file (unrecognised header)');
}

/** The FileVersion of a binary FBX header (7400 for FBX 7.4), after checking the header. */
export function fbxVersion(bytes: Uint8Array): number {
  if (bytes.length < HEADER_SIZE)
    throw new ImportError(`truncated FBX header (${bytes.length} bytes)`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  return view.getUint32(23, true);
}

// Animation values beyond this (degrees, centimetres) are corruption, and FBXLoader would
// subdivide a rotation key span of that size into spans of 180 degrees without end.
const MAX_KEY_VALUE = 1e6;

function checkKeyValues(
  data: Uint8Array,
  encoding: number,
  length: number,
  type: string,
  at: number,
): void {
  let raw = data;
  if (encoding === 1) {
    try {
      raw = unzlibSync(data);
    } catch {
      throw new ImportError(`corrupt FBX: the compressed key values at byte ${at} do not inflate`);
    }
  }
  const size = ELEMENT_SIZE[type];
  if (raw.length !== length * size)
    throw new ImportError(
      `corrupt FBX: the key values at byte ${at} hold ${raw.length} bytes, not ${length * size}`,
    );
  const view = new DataView(raw.buffer, raw.byteOffset, raw.byteLength);
  for (let k = 0; k < length; k++) {
    const v = size === 4 ? view.getFloat32(k * 4, true) : view.getFloat64(k * 8, true);
    if (!(Math.abs(v) <= MAX_KEY_VALUE))
      throw new ImportError(`corrupt FBX: an animation key value at byte ${at} is ${v}`);
  }
}

/** Throws an ImportError naming the first structural problem of a binary FBX file. */
export function checkBinaryFbx(bytes: Uint8Array): number {
  const version = fbxVersion(bytes);
  if (version < 7000)
    throw new ImportError(
      `FBX ${(version / 1000).toFixed(1)} (FileVersion ${version}) is too old: export it as binary FBX 7.x`,
    );
  if (version > 7999) throw new ImportError(`unknown FBX FileVersion ${version}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const wide = version >= 7500;
  const nullSize = wide ? 25 : 13;
  const word = (at: number): number => {
    if (wide) {
      const v = view.getBigUint64(at, true);
      return v > BigInt(Number.MAX_SAFE_INTEGER) ? Number.MAX_SAFE_INTEGER : Number(v);
    }
    return view.getUint32(at, true);
  };
  const w = wide ? 8 : 4;
  const size = bytes.length;
  let nodes = 0;

  const need = (at: number, n: number, what: string): void => {
    if (at + n > size)
      throw new ImportError(
        `truncated FBX: ${what} at byte ${at} runs past the end (${size} bytes)`,
      );
  };

  // Returns the offset after the last property.
  const properties = (at: number, count: number, end: number, node: string): number => {
    for (let k = 0; k < count; k++) {
      need(at, 1, `property ${k} of ${node}`);
      const type = String.fromCharCode(bytes[at]);
      at += 1;
      if (type in SCALAR_SIZE) at += SCALAR_SIZE[type];
      else if (type === 'S' || type === 'R') {
        need(at, 4, `property ${k} of ${node}`);
        at += 4 + view.getUint32(at, true);
      } else if (type in ELEMENT_SIZE) {
        need(at, 12, `array property ${k} of ${node}`);
        const length = view.getUint32(at, true);
        const encoding = view.getUint32(at + 4, true);
        const stored = view.getUint32(at + 8, true);
        const bytesWanted = length * ELEMENT_SIZE[type];
        if (encoding === 0 && stored !== bytesWanted)
          throw new ImportError(
            `corrupt FBX: array of ${node} at byte ${at} says ${length} elements but stores ${stored} bytes`,
          );
        if (encoding !== 0 && encoding !== 1)
          throw new ImportError(
            `corrupt FBX: array of ${node} at byte ${at} has unknown encoding ${encoding}`,
          );
        if (bytesWanted > MAX_ARRAY_BYTES)
          throw new ImportError(
            `corrupt FBX: array of ${node} at byte ${at} claims ${length} elements`,
          );
        if (node === 'KeyValueFloat' && (type === 'f' || type === 'd'))
          checkKeyValues(bytes.subarray(at + 12, at + 12 + stored), encoding, length, type, at);
        at += 12 + stored;
      } else
        throw new ImportError(
          `corrupt FBX: unknown property type 0x${bytes[at - 1].toString(16)} in ${node} at byte ${at - 1}`,
        );
      if (at > end)
        throw new ImportError(
          `corrupt FBX: the properties of ${node} run past its end (byte ${end})`,
        );
    }
    return at;
  };

  // Returns the offset after the node, or -1 for the null record that closes a list.
  const node = (at: number, limit: number, depth: number, names?: Set<string>): number => {
    if (depth > MAX_DEPTH)
      throw new ImportError(`corrupt FBX: nodes nested deeper than ${MAX_DEPTH} at byte ${at}`);
    need(at, 3 * w + 1, 'a node record');
    const end = word(at);
    const count = word(at + w);
    const listLength = word(at + 2 * w);
    const nameLength = bytes[at + 3 * w];
    if (end === 0 && count === 0 && listLength === 0 && nameLength === 0) return -1;
    if (end <= at || end > limit)
      throw new ImportError(
        `corrupt FBX: the node record at byte ${at} ends at byte ${end}, outside ${at}..${limit}`,
      );
    const nameAt = at + 3 * w + 1;
    need(nameAt, nameLength, 'a node name');
    const raw = new TextDecoder('latin1').decode(bytes.subarray(nameAt, nameAt + nameLength));
    // A corrupt name is shown as its position only.
    const name = /^[A-Za-z0-9_ ]{1,40}$/.test(raw) ? raw : '';
    names?.add(name);
    const propsAt = nameAt + nameLength;
    if (propsAt + listLength > end)
      throw new ImportError(
        `corrupt FBX: the properties of ${name || 'a node'} at byte ${propsAt} run past the node's end`,
      );
    if (properties(propsAt, count, propsAt + listLength, name || 'a node') !== propsAt + listLength)
      throw new ImportError(
        `corrupt FBX: the properties of ${name || 'a node'} at byte ${propsAt} do not fill their ${listLength} bytes`,
      );
    nodes++;
    let child = propsAt + listLength;
    while (child < end) {
      const next = node(child, end, depth + 1);
      child = next < 0 ? child + nullSize : next;
    }
    return end;
  };

  // As FBXLoader's BinaryParser: top-level records until the footer (160 bytes, 16-aligned).
  const endOfContent = (offset: number): boolean =>
    size % 16 === 0 ? ((offset + 160 + 16) & ~0xf) >= size : offset + 160 + 16 >= size;
  let at = HEADER_SIZE;
  const sections = new Set<string>();
  while (!endOfContent(at)) {
    const next = node(at, size, 0, sections);
    at = next < 0 ? at + nullSize : next;
  }
  // A file cut short passes the walk above; its last sections are gone.
  for (const needed of ['Objects', 'Connections'])
    if (!sections.has(needed))
      throw new ImportError(`truncated FBX: no ${needed} section in its ${size} bytes`);
  if (nodes === 0) throw new ImportError('the FBX file holds no nodes');
  return version;
}
