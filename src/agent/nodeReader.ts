/** Reading a model folder from the file system, for Node (the CLI, tests, benchmarks). */
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { ManifestError } from './manifestError.ts';
import type { ModelReader } from './sessions.ts';

export function directoryReader(dir: string): ModelReader {
  return async (file) => {
    try {
      return new Uint8Array(await readFile(join(dir, file)));
    } catch (e) {
      throw new ManifestError(
        `cannot read ${join(dir, file)} (${(e as NodeJS.ErrnoException).code ?? e})`,
      );
    }
  };
}
