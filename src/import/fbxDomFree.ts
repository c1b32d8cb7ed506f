/**
 * Takes out of an FBX file what would make three.js's FBXLoader reach for the DOM, before the
 * loader sees it; the importer needs only the skeleton and its animation, in Node as in the
 * browser, and installs no DOM shims. Two things do:
 * - a camera model: createCamera reads window.innerWidth when the camera has no AspectWidth;
 * - an embedded image (Video's Content): parseImage makes a blob URL of it (URL.createObjectURL),
 *   a leak in the browser and the DOM's job elsewhere.
 * In binary FBX both are renamed in place to strings of the same length, so every record's
 * offsets stay valid: a camera model's type "Camera" becomes "Null" (NUL-padded, which the loader
 * cuts off), for which the loader builds a plain Group, and "Content" becomes "Skipped", which it
 * ignores; the texture then goes by its file name to the importer's placeholder loader. ASCII FBX
 * embeds images as base64 data URIs, which reach the placeholder loader without a DOM; only its
 * camera models are renamed.
 */
import { childrenNamed, propertyValue, readFbxNodes } from './fbxNodes.ts';

const CAMERA = 'Camera';
const NULL_TYPE = 'Null\0\0';
const CONTENT = 'Content';
const SKIPPED = 'Skipped';

/** The bytes of a checked binary FBX with camera models and embedded images neutralised. */
export function domFreeBinaryFbx(bytes: Uint8Array): Uint8Array {
  const doc = readFbxNodes(bytes);
  const patches: { at: number; text: string }[] = [];
  for (const objects of doc.nodes.filter((n) => n.name === 'Objects')) {
    for (const model of childrenNamed(objects, 'Model')) {
      const type = model.properties[2];
      if (type?.type === 'S' && propertyValue(type) === CAMERA && type.payload.length === 4 + 6)
        patches.push({ at: type.offset + 5, text: NULL_TYPE });
    }
    for (const video of childrenNamed(objects, 'Video'))
      for (const content of childrenNamed(video, CONTENT))
        patches.push({ at: content.nameOffset, text: SKIPPED });
  }
  if (patches.length === 0) return bytes;
  const out = Uint8Array.from(bytes);
  for (const { at, text } of patches)
    for (let k = 0; k < text.length; k++) out[at + k] = text.charCodeAt(k);
  return out;
}

// `Model: 123, "Model::Camera", "Camera" {`: the third value is the model's type.
const ASCII_CAMERA_MODEL = /^(\s*Model:\s*[^,\n]+,\s*"[^"\n]*",\s*)"Camera"/gm;

/** The bytes of an ASCII FBX with its camera models' type renamed to Null. */
export function domFreeAsciiFbx(bytes: Uint8Array): Uint8Array {
  const text = new TextDecoder().decode(bytes);
  if (!ASCII_CAMERA_MODEL.test(text)) return bytes;
  ASCII_CAMERA_MODEL.lastIndex = 0;
  return new TextEncoder().encode(text.replace(ASCII_CAMERA_MODEL, '$1"Null"'));
}
