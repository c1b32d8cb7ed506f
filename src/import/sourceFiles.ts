/** Lists the motion files named on a command line (directories are searched recursively). */
import { readFileSync, readdirSync, statSync } from 'node:fs';
import { join } from 'node:path';
import type { SourceFile } from './importBatch.ts';

export const MOTION_EXTENSIONS = /\.(fbx|glb|gltf)$/i;

/** Paths of the motion files under `paths`, sorted within each directory. */
export function listMotionFiles(paths: string[]): string[] {
  const out: string[] = [];
  const walk = (p: string, explicit: boolean) => {
    let st;
    try {
      st = statSync(p);
    } catch {
      if (explicit) out.push(p); // reported as unreadable when read
      return;
    }
    if (st.isDirectory()) {
      for (const name of readdirSync(p).sort()) walk(join(p, name), false);
    } else if (explicit || MOTION_EXTENSIONS.test(p)) out.push(p);
  };
  for (const p of paths) walk(p, true);
  return out;
}

/** Reads a file; an unreadable one comes back with `error` instead of bytes. */
export function readSource(path: string): SourceFile | { path: string; error: string } {
  try {
    return { path, bytes: new Uint8Array(readFileSync(path)) };
  } catch (e) {
    return {
      path,
      error: `cannot read the file (${(e as NodeJS.ErrnoException).code ?? (e as Error).message})`,
    };
  }
}
