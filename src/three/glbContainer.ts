/**
 * The binary glTF (GLB) container, checked before a loader reads it: three.js's GLTFLoader
 * reports a cut-off file as "Invalid typed array length", which names neither the file nor the
 * problem. The layout is the glTF 2.0 specification's, section 4.4: a 12-byte header (magic
 * 'glTF', version, total length), then chunks of [length, type, data], JSON first.
 */
const MAGIC = 0x46546c67; // 'glTF', little-endian
const JSON_CHUNK = 0x4e4f534a; // 'JSON'
const HEADER_BYTES = 12;
const CHUNK_HEADER_BYTES = 8;

/** Whether `bytes` start as a GLB does (the magic 'glTF'). */
function isGlb(bytes: Uint8Array): boolean {
  return (
    bytes.byteLength >= 4 &&
    new DataView(bytes.buffer, bytes.byteOffset, 4).getUint32(0, true) === MAGIC
  );
}

/**
 * What is wrong with a GLB's container, in plain words, or null when its header and chunks fit
 * in the file (or it is not a GLB at all: that is the loader's to say).
 */
export function glbProblem(bytes: Uint8Array): string | null {
  if (!isGlb(bytes)) return null;
  const size = bytes.byteLength;
  if (size < HEADER_BYTES)
    return `it is cut off: ${size} bytes, shorter than a GLB header (${HEADER_BYTES})`;
  const view = new DataView(bytes.buffer, bytes.byteOffset, size);
  const version = view.getUint32(4, true);
  if (version !== 2) return `it is GLB version ${version}; only version 2 is read`;
  const declared = view.getUint32(8, true);
  if (declared > size) return `it is cut off: ${size} bytes of the ${declared} its header declares`;
  for (let offset = HEADER_BYTES, k = 0; offset < declared; k++) {
    if (offset + CHUNK_HEADER_BYTES > declared)
      return `it is cut off in the header of chunk ${k}, at byte ${offset}`;
    const length = view.getUint32(offset, true);
    if (k === 0 && view.getUint32(offset + 4, true) !== JSON_CHUNK)
      return 'its first chunk is not the JSON chunk a GLB starts with';
    const end = offset + CHUNK_HEADER_BYTES + length;
    if (end > declared)
      return `it is cut off: chunk ${k} runs to byte ${end}, past the file's ${declared}`;
    offset = end;
  }
  return null;
}
