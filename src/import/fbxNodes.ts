/**
 * Binary FBX 7.x node records as a tree, and the tree back as bytes: the layout FBXLoader's
 * BinaryParser reads (27-byte header, node records with absolute end offsets, 32-bit fields
 * below FileVersion 7500 and 64-bit from it, a null record closing each list of children, the
 * footer). Property payloads are kept as the file's bytes (arrays stay compressed), so reading
 * and writing an unchanged file gives it back byte for byte. Read only files that passed
 * checkBinaryFbx: this reader trusts their structure.
 */
import { ImportError } from './fbxCheck.ts';

export interface FbxProperty {
  /** The type code: C Y I L F D S R, or an array code b i l f d. */
  type: string;
  /** The bytes after the type code (length prefix included for strings, raw and arrays). */
  payload: Uint8Array;
  /** Where the type code sits in the bytes read (-1 for a property made here). */
  offset: number;
}

export interface FbxNode {
  name: string;
  properties: FbxProperty[];
  children: FbxNode[];
  /** Whether the record ends with a null record (always when it has children). */
  nullTerminated: boolean;
  /** Where the record's name sits in the bytes read (-1 for a node made here). */
  nameOffset: number;
}

export interface FbxDocument {
  version: number;
  /** The 27 header bytes (magic and FileVersion). */
  header: Uint8Array;
  nodes: FbxNode[];
  /** The 16 bytes that open the footer (the FBX SDK writes a file-specific code there). */
  footerId: Uint8Array;
}

const HEADER_SIZE = 27;
const SCALAR_SIZE: Record<string, number> = { C: 1, Y: 2, I: 4, F: 4, D: 8, L: 8 };
const ARRAY_TYPES = new Set(['b', 'i', 'l', 'f', 'd']);
const FOOTER_MAGIC = Uint8Array.from([
  0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e, 0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b,
]);
const latin1 = new TextDecoder('latin1');

const wideRecords = (version: number) => version >= 7500;

/** The node tree of a binary FBX file. */
export function readFbxNodes(bytes: Uint8Array): FbxDocument {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const version = view.getUint32(23, true);
  const wide = wideRecords(version);
  const w = wide ? 8 : 4;
  const word = (at: number) =>
    wide ? Number(view.getBigUint64(at, true)) : view.getUint32(at, true);
  const inside = (at: number, n: number) => {
    if (at < 0 || at + n > bytes.length)
      throw new ImportError(`corrupt FBX: a node record at byte ${at} runs past the end`);
  };

  const property = (at: number): [FbxProperty, number] => {
    inside(at, 1);
    const type = String.fromCharCode(bytes[at]);
    // Strings and raw data: a 4-byte length; arrays: length, encoding, then their byte count.
    const lengthAt = type === 'S' || type === 'R' ? 0 : ARRAY_TYPES.has(type) ? 8 : -1;
    let size: number;
    if (type in SCALAR_SIZE) size = SCALAR_SIZE[type];
    else if (lengthAt >= 0) {
      inside(at + 1, lengthAt + 4);
      size = lengthAt + 4 + view.getUint32(at + 1 + lengthAt, true);
    } else throw new ImportError(`corrupt FBX: unknown property type at byte ${at}`);
    inside(at + 1, size);
    return [{ type, payload: bytes.subarray(at + 1, at + 1 + size), offset: at }, at + 1 + size];
  };

  // Returns the node and the offset after it, or null for a null record.
  const node = (at: number): [FbxNode | null, number] => {
    inside(at, 3 * w + 1);
    const end = word(at);
    const count = word(at + w);
    const nameLength = bytes[at + 3 * w];
    const nameOffset = at + 3 * w + 1;
    if (end === 0) return [null, nameOffset + nameLength];
    inside(nameOffset, nameLength);
    const name = latin1.decode(bytes.subarray(nameOffset, nameOffset + nameLength));
    const properties: FbxProperty[] = [];
    let next = nameOffset + nameLength;
    for (let k = 0; k < count; k++) {
      const [p, after] = property(next);
      properties.push(p);
      next = after;
    }
    const children: FbxNode[] = [];
    let nullTerminated = false;
    while (next < end) {
      const [child, after] = node(next);
      if (child) children.push(child);
      else nullTerminated = true;
      next = after;
    }
    return [{ name, properties, children, nullTerminated, nameOffset }, end];
  };

  // Top-level records until the footer, as FBXLoader's BinaryParser decides it.
  const size = bytes.length;
  const endOfContent = (offset: number): boolean =>
    size % 16 === 0 ? ((offset + 160 + 16) & ~0xf) >= size : offset + 160 + 16 >= size;
  const nodes: FbxNode[] = [];
  let at = HEADER_SIZE;
  while (!endOfContent(at)) {
    const [n, after] = node(at);
    at = after;
    if (n) nodes.push(n);
    else break; // the null record that closes the top level; the footer follows
  }
  inside(at, 16);
  return {
    version,
    header: bytes.slice(0, HEADER_SIZE),
    nodes,
    footerId: bytes.slice(at, at + 16),
  };
}

function propertyBytes(p: FbxProperty): number {
  return 1 + p.payload.length;
}

function nodeBytes(n: FbxNode, w: number): number {
  let size = 3 * w + 1 + n.name.length;
  for (const p of n.properties) size += propertyBytes(p);
  for (const c of n.children) size += nodeBytes(c, w);
  if (n.children.length || n.nullTerminated) size += 3 * w + 1;
  return size;
}

/** The bytes of a document: header, records, the closing null record and the footer. */
export function writeFbxNodes(doc: FbxDocument): Uint8Array {
  const wide = wideRecords(doc.version);
  const w = wide ? 8 : 4;
  const nullSize = 3 * w + 1;
  let content = HEADER_SIZE + nullSize;
  for (const n of doc.nodes) content += nodeBytes(n, w);
  const afterId = content + 16;
  // The SDK pads the footer id to a 16-byte boundary, a whole 16 bytes when already there.
  const padding = 16 - (afterId % 16);
  const out = new Uint8Array(afterId + padding + 4 + 4 + 120 + 16);
  const view = new DataView(out.buffer);
  const putWord = (at: number, v: number) =>
    wide ? view.setBigUint64(at, BigInt(v), true) : view.setUint32(at, v, true);
  out.set(doc.header.subarray(0, HEADER_SIZE), 0);
  view.setUint32(23, doc.version, true);

  const write = (n: FbxNode, at: number): number => {
    if (n.name.length > 255 || /[^\x20-\x7e]/.test(n.name))
      throw new Error(
        `FBX node name '${n.name}' must be printable ASCII of at most 255 characters`,
      );
    const end = at + nodeBytes(n, w);
    putWord(at, end);
    putWord(at + w, n.properties.length);
    let p = at + 3 * w + 1 + n.name.length;
    let listLength = 0;
    for (const q of n.properties) listLength += propertyBytes(q);
    putWord(at + 2 * w, listLength);
    out[at + 3 * w] = n.name.length;
    for (let k = 0; k < n.name.length; k++) out[at + 3 * w + 1 + k] = n.name.charCodeAt(k);
    for (const q of n.properties) {
      out[p] = q.type.charCodeAt(0);
      out.set(q.payload, p + 1);
      p += propertyBytes(q);
    }
    for (const c of n.children) p = write(c, p);
    // The null record is all zeros, as the buffer already is.
    return end;
  };

  let at = HEADER_SIZE;
  for (const n of doc.nodes) at = write(n, at);
  at += nullSize;
  out.set(doc.footerId.subarray(0, 16), at);
  view.setUint32(afterId + padding + 4, doc.version, true);
  out.set(FOOTER_MAGIC, out.length - 16);
  return out;
}

/** Makers of properties for nodes built here. */
export const fbxProperty = {
  string(value: string): FbxProperty {
    const text = new TextEncoder().encode(value);
    const payload = new Uint8Array(4 + text.length);
    new DataView(payload.buffer).setUint32(0, text.length, true);
    payload.set(text, 4);
    return { type: 'S', payload, offset: -1 };
  },
  raw(bytes: Uint8Array): FbxProperty {
    const payload = new Uint8Array(4 + bytes.length);
    new DataView(payload.buffer).setUint32(0, bytes.length, true);
    payload.set(bytes, 4);
    return { type: 'R', payload, offset: -1 };
  },
  int64(value: number | bigint): FbxProperty {
    const payload = new Uint8Array(8);
    new DataView(payload.buffer).setBigInt64(0, BigInt(value), true);
    return { type: 'L', payload, offset: -1 };
  },
  int32(value: number): FbxProperty {
    const payload = new Uint8Array(4);
    new DataView(payload.buffer).setInt32(0, value, true);
    return { type: 'I', payload, offset: -1 };
  },
  double(value: number): FbxProperty {
    const payload = new Uint8Array(8);
    new DataView(payload.buffer).setFloat64(0, value, true);
    return { type: 'D', payload, offset: -1 };
  },
};

/** A scalar or string property's value (strings up to their first NUL, as FBXLoader reads them). */
export function propertyValue(p: FbxProperty): string | number | bigint | boolean | Uint8Array {
  const view = new DataView(p.payload.buffer, p.payload.byteOffset, p.payload.byteLength);
  switch (p.type) {
    case 'S': {
      const text = p.payload.subarray(4);
      const nul = text.indexOf(0);
      return new TextDecoder().decode(nul >= 0 ? text.subarray(0, nul) : text);
    }
    case 'R':
      return p.payload.subarray(4);
    case 'C':
      return p.payload[0] !== 0;
    case 'Y':
      return view.getInt16(0, true);
    case 'I':
      return view.getInt32(0, true);
    case 'F':
      return view.getFloat32(0, true);
    case 'D':
      return view.getFloat64(0, true);
    case 'L':
      return view.getBigInt64(0, true);
    default:
      return p.payload;
  }
}

/** The node's children named `name`. */
export function childrenNamed(node: { children: FbxNode[] }, name: string): FbxNode[] {
  return node.children.filter((c) => c.name === name);
}
