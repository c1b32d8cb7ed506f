/**
 * Parses an FBX or glTF/GLB file's bytes with three.js's own loaders, in Node as in the browser.
 * Textures are never needed to import motion, so every image goes to a placeholder loader: in
 * Node there is no DOM to decode them, and in the browser it saves the work. FBX files first lose
 * what would make FBXLoader use the DOM itself (fbxDomFree.ts).
 */
import { LoadingManager, Texture, type AnimationClip, type Object3D } from 'three';
import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { ImportError, checkBinaryFbx, sniffFormat, type FileKind } from './fbxCheck.ts';
import { domFreeAsciiFbx, domFreeBinaryFbx } from './fbxDomFree.ts';

export interface LoadedFile {
  kind: FileKind;
  root: Object3D;
  animations: AnimationClip[];
}

class PlaceholderTextureLoader {
  path = '';
  crossOrigin = 'anonymous';
  setPath(path: string): this {
    this.path = path;
    return this;
  }
  setCrossOrigin(): this {
    return this;
  }
  load(): Texture {
    return new Texture();
  }
  loadAsync(): Promise<Texture> {
    return Promise.resolve(new Texture());
  }
}

function textureFreeManager(): LoadingManager {
  const manager = new LoadingManager();
  // getHandler() is asked with the image's extension (FBX: '.png', '.tga', '.' + whatever follows
  // the file name's last dot) or URL (glTF); match them all, so FBXLoader's own TextureLoader
  // (which needs the DOM's image element) is never used.
  manager.addHandler(/.*/, new PlaceholderTextureLoader() as never);
  return manager;
}

function asArrayBuffer(bytes: Uint8Array): ArrayBuffer {
  return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
}

/**
 * A loader's message as one printable line: a JSON error quotes the file's own bytes, newlines,
 * NULs and all.
 */
function printable(message: string): string {
  const line = String(message)
    .replace(/\s+/g, ' ')
    .replace(/[^\x20-\x7e]/g, '?')
    .trim();
  return line.length > 200 ? `${line.slice(0, 197)}...` : line;
}

/**
 * What a loader's throw says about the file. Its own messages are kept; a JavaScript error from
 * inside it (a reference into the file that leads nowhere, a read past a buffer's end) means
 * the file is corrupt, and says which field it lacked rather than 'undefined'.
 */
function loaderProblem(e: unknown): string {
  const message = printable(e instanceof Error ? e.message : String(e));
  const missing = /Cannot read properties of (?:undefined|null) \(reading '([^']*)'\)/.exec(
    message,
  );
  if (missing) return `the file is corrupt: it lacks the '${missing[1]}' the loader looked for`;
  if (e instanceof TypeError || e instanceof RangeError)
    return `the file is corrupt: ${message.replace(/\b(undefined|null)\b/g, 'a missing value')}`;
  return `the three.js loader failed: ${message}`;
}

/** Parses the file; a file the loaders cannot read becomes an ImportError naming why. */
export async function loadAnimatedFile(bytes: Uint8Array): Promise<LoadedFile> {
  const kind = sniffFormat(bytes);
  if (kind === 'fbx-binary') {
    checkBinaryFbx(bytes);
    bytes = domFreeBinaryFbx(bytes);
  } else if (kind === 'fbx-ascii') bytes = domFreeAsciiFbx(bytes);
  const silenced = silenceLoaderWarnings();
  try {
    if (kind === 'glb' || kind === 'gltf') {
      const gltf = await new GLTFLoader(textureFreeManager()).parseAsync(asArrayBuffer(bytes), '');
      return { kind, root: gltf.scene, animations: gltf.animations };
    }
    const root = new FBXLoader(textureFreeManager()).parse(asArrayBuffer(bytes), '');
    return { kind, root, animations: root.animations };
  } catch (e) {
    if (e instanceof ImportError) throw e;
    const what = kind === 'glb' || kind === 'gltf' ? 'glTF' : 'FBX';
    throw new ImportError(`unreadable ${what} (${loaderProblem(e)})`);
  } finally {
    silenced.restore();
  }
}

/**
 * FBXLoader warns on the console about things that do not matter for motion (skin weights,
 * unsupported material properties); keep them, but out of the import report's way.
 */
export function silenceLoaderWarnings(): { restore(): void; messages: string[] } {
  // Corrupt files also make three.js log errors (with whole objects) it then recovers from.
  const { warn, error } = console;
  const messages: string[] = [];
  console.warn = console.error = (...args: unknown[]) => {
    messages.push(args.map(String).join(' ').slice(0, 200));
  };
  return {
    messages,
    restore: () => {
      console.warn = warn;
      console.error = error;
    },
  };
}
