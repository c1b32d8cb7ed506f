/**
 * The agent's files for the page. agent.json is read and checked first, before the ONNX files,
 * so that the characters stand in its rest pose (and idle around it) while the models load; the
 * reader keeps each file it fetched, so the pool and the style fit's own models reuse them.
 */
import { ManifestError, checkManifest, type AgentManifest } from '../src/agent/manifest.ts';
import type { ModelReader } from '../src/agent/sessions.ts';
import type { Rig } from '../src/rig/rig.ts';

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

/** agent.json, parsed and checked against the rig (a ManifestError names the problem). */
export async function readManifest(read: ModelReader, rig: Rig): Promise<AgentManifest> {
  const text = new TextDecoder().decode(await read('agent.json'));
  let parsed: unknown;
  try {
    parsed = JSON.parse(text);
  } catch (e) {
    throw new ManifestError(`agent.json is not valid JSON (${(e as Error).message})`);
  }
  return checkManifest(parsed, rig);
}
