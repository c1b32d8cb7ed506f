/**
 * The three ONNX models in onnxruntime-web (wasm), in the browser and in Node, checked against
 * the manifest: every name and feature size must match, and so must each file's sha256.
 */
import * as ort from 'onnxruntime-web';
import {
  ManifestError,
  MODEL_NAMES,
  checkManifest,
  tensorSizes,
  type AgentManifest,
  type ModelName,
} from './manifest.ts';
import type { Rig } from '../rig/rig.ts';

/** Reads a file of the model folder: `fetch` against a URL in the browser, the file system in Node. */
export type ModelReader = (file: string) => Promise<Uint8Array>;

export function urlReader(base: string, fetchFn: typeof fetch = fetch): ModelReader {
  const root = base.endsWith('/') ? base : `${base}/`;
  return async (file) => {
    const url = new URL(file, new URL(root, globalThis.location?.href ?? 'file:///'));
    const res = await fetchFn(url);
    if (!res.ok) throw new ManifestError(`cannot load ${url.pathname}: HTTP ${res.status}`);
    return new Uint8Array(await res.arrayBuffer());
  };
}

export interface AgentModels {
  manifest: AgentManifest;
  sessions: Record<ModelName, ort.InferenceSession>;
  /** The fused step model, where the manifest has one. */
  step: ort.InferenceSession | null;
  /** The batch size the sessions are fixed to, or null where any batch runs. */
  batch: number | null;
}

async function sha256Hex(bytes: Uint8Array): Promise<string> {
  const digest = await globalThis.crypto.subtle.digest('SHA-256', bytes as Uint8Array<ArrayBuffer>);
  return Array.from(new Uint8Array(digest), (b) => b.toString(16).padStart(2, '0')).join('');
}

let configured = false;
function configureOrt(): void {
  if (configured) return;
  // One thread: the models are small, and worker threads cost more than they save.
  ort.env.wasm.numThreads = 1;
  configured = true;
}

/**
 * `batch` fixes the models' batch dimension B (a pool always runs the same number of agents):
 * onnxruntime then folds the graph's shape arithmetic once, which saves about 6 us a call.
 */
export async function loadModels(
  read: ModelReader,
  rig: Rig,
  batch?: number,
): Promise<AgentModels> {
  if (batch !== undefined && (!Number.isInteger(batch) || batch < 1))
    throw new Error(`the models' batch size must be a positive integer, not ${batch}`);
  configureOrt();
  let parsed: unknown;
  const text = new TextDecoder().decode(await read('agent.json'));
  try {
    parsed = JSON.parse(text);
  } catch (e) {
    throw new ManifestError(`agent.json is not valid JSON (${(e as Error).message})`);
  }
  const manifest = checkManifest(parsed, rig);
  const sizes = tensorSizes(manifest);
  const sessions = {} as Record<ModelName | 'step', ort.InferenceSession>;
  const names: (ModelName | 'step')[] = manifest.models.step
    ? [...MODEL_NAMES, 'step']
    : MODEL_NAMES;
  for (const name of names) {
    const entry = manifest.models[name]!;
    const bytes = await read(entry.file);
    const hash = await sha256Hex(bytes);
    if (hash !== entry.sha256)
      throw new ManifestError(
        `${entry.file} does not match agent.json (sha256 ${hash.slice(0, 12)}, expected ${entry.sha256.slice(0, 12)})`,
      );
    let session: ort.InferenceSession;
    try {
      session = await ort.InferenceSession.create(bytes, {
        executionProviders: ['wasm'],
        graphOptimizationLevel: 'all',
        ...(batch === undefined ? {} : { freeDimensionOverrides: { B: batch } }),
      });
    } catch (e) {
      throw new ManifestError(
        `${entry.file} is not a loadable ONNX model (${(e as Error).message})`,
      );
    }
    const names = (xs: readonly string[]) => xs.join(',');
    if (names(session.inputNames) !== entry.inputs.map((t) => t.name).join(','))
      throw new ManifestError(
        `${entry.file}: inputs [${names(session.inputNames)}] do not match agent.json`,
      );
    if (names(session.outputNames) !== entry.outputs.map((t) => t.name).join(','))
      throw new ManifestError(
        `${entry.file}: outputs [${names(session.outputNames)}] do not match agent.json`,
      );
    const meta = [...session.inputMetadata, ...session.outputMetadata];
    for (const m of meta) {
      if (!m.isTensor) continue;
      const declared = sizes[`${name}.${m.name}`];
      if (m.shape[1] !== declared)
        throw new ManifestError(
          `${entry.file}: ${m.name} has ${m.shape[1]} features, agent.json says ${declared}`,
        );
    }
    sessions[name] = session;
  }
  const { step = null, ...three } = sessions;
  return { manifest, sessions: three, step, batch: batch ?? null };
}
