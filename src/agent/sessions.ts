/**
 * An agent's ONNX models (the fused step model, or the three per-model files) in onnxruntime-web,
 * in the browser and in Node, checked against the manifest: every name and feature size must
 * match, and so must each file's sha256.
 */
// The wasm backend alone: the default build also ships WebGPU's (JSEP) wasm, twice the size.
import * as ort from 'onnxruntime-web/wasm';
import {
  ManifestError,
  MODEL_NAMES,
  checkManifest,
  tensorSizes,
  type AgentManifest,
  type ModelName,
} from './manifest.ts';
import type { Rig } from '../rig/rig.ts';
import { fetchModelFile } from './fetchModelFile.ts';

/** Reads a file of the model folder: `fetch` against a URL in the browser, the file system in Node. */
export type ModelReader = (file: string) => Promise<Uint8Array>;

export function urlReader(base: string, fetchFn: typeof fetch = fetch): ModelReader {
  const root = base.endsWith('/') ? base : `${base}/`;
  return (file) => {
    const folder = new URL(root, globalThis.location?.href ?? 'file:///');
    return fetchModelFile(
      new URL(file, folder),
      fetchFn,
      `serve the agent's folder (agent.json and the .onnx files it names) at ${folder.href}`,
    );
  };
}

export interface AgentModels {
  manifest: AgentManifest;
  /** The three models, or null where the fused step model alone was loaded. */
  sessions: Record<ModelName, ort.InferenceSession> | null;
  /** The fused step model, or null where the manifest has none or the three were asked for. */
  step: ort.InferenceSession | null;
  /** The batch size the sessions are fixed to, or null where any batch runs. */
  batch: number | null;
}

export interface LoadOptions {
  /**
   * Fixes the models' batch dimension B (a pool always runs the same number of agents):
   * onnxruntime then folds the graph's shape arithmetic once, which saves about 6 us a call.
   */
  batch?: number;
  /**
   * Load `step.onnx` alone where the manifest has it (true, the default); false loads the three
   * files instead (for comparing them with it).
   */
  fused?: boolean;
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

/** agent.json, parsed and checked against the rig (a ManifestError names the problem). */
export async function readManifest(read: ModelReader, rig: Rig): Promise<AgentManifest> {
  const text = new TextDecoder().decode(await read('agent.json'));
  let parsed: unknown;
  try {
    parsed = JSON.parse(text);
  } catch (e) {
    if (text.trimStart().startsWith('<'))
      throw new ManifestError(
        'agent.json is an HTML page, not JSON: the reader was answered with a page (a server that does not serve the file where it was asked for)',
      );
    throw new ManifestError(`agent.json is not valid JSON (${(e as Error).message})`);
  }
  return checkManifest(parsed, rig);
}

/** One model file of the manifest, read, hashed and opened, its inputs and outputs checked. */
async function openModel(
  read: ModelReader,
  manifest: AgentManifest,
  name: ModelName | 'step',
  batch: number | undefined,
): Promise<ort.InferenceSession> {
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
    throw new ManifestError(`${entry.file} is not a loadable ONNX model (${(e as Error).message})`);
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
  const sizes = tensorSizes(manifest);
  for (const m of [...session.inputMetadata, ...session.outputMetadata]) {
    if (!m.isTensor) continue;
    const declared = sizes[`${name}.${m.name}`];
    if (m.shape[1] !== declared)
      throw new ManifestError(
        `${entry.file}: ${m.name} has ${m.shape[1]} features, agent.json says ${declared}`,
      );
  }
  return session;
}

/**
 * Reads agent.json through `read`, checks it against the rig, and opens the models it names:
 * `step.onnx` alone by default (the three files only where the manifest has no step model, or
 * with `fused: false`), so a page fetches only the file it runs.
 */
export async function loadModels(
  read: ModelReader,
  rig: Rig,
  options: LoadOptions = {},
): Promise<AgentModels> {
  const { batch, fused = true } = options;
  if (batch !== undefined && (!Number.isInteger(batch) || batch < 1))
    throw new Error(`the models' batch size must be a positive integer, not ${batch}`);
  configureOrt();
  const manifest = await readManifest(read, rig);
  if (fused && manifest.models.step) {
    const step = await openModel(read, manifest, 'step', batch);
    return { manifest, sessions: null, step, batch: batch ?? null };
  }
  const sessions = {} as Record<ModelName, ort.InferenceSession>;
  for (const name of MODEL_NAMES) sessions[name] = await openModel(read, manifest, name, batch);
  return { manifest, sessions, step: null, batch: batch ?? null };
}
