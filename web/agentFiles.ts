/**
 * The agent's files for the page: the reader keeps each file it fetched, so that agent.json, read
 * first for the rest pose the characters stand in while the models load, and the files the pool
 * and the style fit's own models open are fetched once.
 */
import type { ModelReader } from '../src/index.ts';

/** `read`, fetching each file once (a failed fetch is tried again next time). */
export function cachedReader(read: ModelReader): ModelReader {
  const files = new Map<string, Promise<Uint8Array>>();
  return (file) => {
    let got = files.get(file);
    if (!got) {
      got = read(file);
      files.set(file, got);
      got.catch(() => files.delete(file));
    }
    return got;
  };
}
