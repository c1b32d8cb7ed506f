/**
 * Every output the CLI writes goes through here, so that a reader (eval, the demo, a training
 * run, the next import) sees the old output or the new one, never half of either, and a failure
 * (a folder in the way, no permission, a full disk, a crash mid-write) leaves nothing behind.
 * Files go to a temporary sibling, NAME.tmp-PID, and are renamed into place; folders are built as
 * a temporary sibling and renamed whole. Every failure path removes the temporary sibling. An
 * error's path may name that sibling: errors.ts's fileProblem names it as NAME.
 */
import { existsSync, lstatSync, mkdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, normalize, resolve } from 'node:path';

export interface OutputFile {
  path: string;
  data: string | Uint8Array;
}

const tmpOf = (path: string) => `${path}.tmp-${process.pid}`;
const keptOf = (path: string) => `${path}.old-${process.pid}`;

/** Writes one file, whole or not at all; an existing file at `path` is replaced. */
export function writeFileAtomic(path: string, data: string | Uint8Array): void {
  writeFilesAtomic([{ path, data }]);
}

/**
 * Writes several files as one: all of them or none. Each is written to its temporary sibling,
 * then each renamed into place, any file it replaces kept aside (NAME.old-PID) until all are
 * in; on a failure every path is put back as it was. A folder where a file is to go is an
 * error (EISDIR), never replaced.
 */
export function writeFilesAtomic(files: readonly OutputFile[]): void {
  const paths = files.map((f) => f.path);
  if (new Set(paths).size !== paths.length)
    throw new Error(`writeFilesAtomic: a path is given twice (${paths.join(', ')})`);
  const written: string[] = [];
  const placed: { path: string; kept: boolean; in: boolean }[] = [];
  try {
    for (const f of files) {
      written.push(f.path); // before the write: a failed write may leave part of its file
      writeFileSync(tmpOf(f.path), f.data);
    }
    for (const f of files) {
      const step = { path: f.path, kept: false, in: false };
      placed.push(step);
      if (existsSync(f.path) && !lstatSync(f.path).isDirectory()) {
        renameSync(f.path, keptOf(f.path));
        step.kept = true;
      }
      renameSync(tmpOf(f.path), f.path);
      step.in = true;
    }
  } catch (e) {
    for (const step of placed.reverse()) {
      if (step.in) rmSync(step.path, { force: true });
      if (step.kept) renameSync(keptOf(step.path), step.path);
    }
    for (const path of written) rmSync(tmpOf(path), { force: true });
    throw e;
  }
  for (const step of placed) if (step.kept) rmSync(keptOf(step.path), { force: true });
}

/**
 * The path to build a folder at, as the user gave it (so errors name their path) less trailing
 * separators, whose sibling is a sibling: '.', '..' and '/' are resolved first.
 */
function folderPath(path: string): string {
  const p = normalize(path).replace(/(.)[\\/]+$/, '$1');
  return /(^|[\\/])\.\.?$|^[\\/]$/.test(p) ? resolve(p) : p;
}

/**
 * Builds the folder `dest` whole: `build` fills a temporary sibling, which is renamed into place;
 * what is at `dest` already is kept aside until the new folder is in, then removed. On a
 * failure the sibling, and any parent folders made for it, are removed, and `dest` is as it was.
 */
export function writeFolderAtomic(dest: string, build: (folder: string) => void): void {
  const path = folderPath(dest);
  const tmp = tmpOf(path);
  const kept = keptOf(path);
  const made = mkdirSync(dirname(path), { recursive: true });
  let moved = false;
  try {
    rmSync(tmp, { recursive: true, force: true });
    mkdirSync(tmp);
    build(tmp);
    if (existsSync(path)) {
      renameSync(path, kept);
      moved = true;
    }
    renameSync(tmp, path);
  } catch (e) {
    rmSync(tmp, { recursive: true, force: true });
    if (moved) renameSync(kept, path);
    if (made) rmSync(made, { recursive: true, force: true });
    throw e;
  }
  if (moved) rmSync(kept, { recursive: true, force: true });
}
