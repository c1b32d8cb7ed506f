/**
 * The messages between a pool and its models' worker (agent/workerEngine.ts, the page's side;
 * agent/inferenceServer.ts, the worker's), and what crosses with them: a rig as plain data (its
 * joint lookup is a function, which postMessage cannot carry) and errors as name and message, so
 * that a worker's error reaches the caller as the error the models would throw in-thread.
 */
import type { Rig } from '../rig/rig.ts';
import { ManifestError } from './manifestError.ts';
import type { StepBatch, StepOutput } from './stepBatch.ts';
import type { CoreOptions } from './stepCore.ts';

/** Either side's end of the channel: a Worker, the worker's global scope, or a MessagePort. */
export interface Endpoint {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  onmessage: ((e: MessageEvent) => void) | null;
  onerror?: ((e: ErrorEvent) => void) | null;
  terminate?(): void;
  close?(): void;
}

export interface ErrorData {
  name: string;
  message: string;
}

export type RigData = Omit<Rig, 'index'>;

export type ToWorker =
  | { type: 'load'; rig: RigData; options: CoreOptions }
  | { type: 'file'; id: number; bytes: Uint8Array | null; error: ErrorData | null }
  | { type: 'step'; batch: StepBatch }
  | { type: 'reset'; row: number; start: Float32Array }
  | { type: 'infer' };

export type FromWorker =
  | { type: 'read'; id: number; file: string }
  | { type: 'loaded'; fused: boolean; movingJoints: Int32Array }
  | { type: 'stepped'; out: StepOutput }
  | { type: 'inferred' }
  | { type: 'failed'; error: ErrorData };

export function rigData(rig: Rig): RigData {
  const data: Partial<Rig> & RigData = { ...rig, joints: [...rig.joints] };
  delete data.index;
  return data;
}

export function rigFromData(data: RigData): Rig {
  const lookup = new Map(data.joints.map((n, i) => [n, i] as const));
  return {
    ...data,
    index(name: string): number {
      const i = lookup.get(name);
      if (i === undefined) throw new Error(`rig has no joint named '${name}'`);
      return i;
    },
  };
}

export function errorData(e: unknown): ErrorData {
  return e instanceof Error
    ? { name: e.name, message: e.message }
    : { name: 'Error', message: String(e) };
}

/** The error as the caller would have had it in-thread: a ManifestError stays one. */
export function errorFrom(data: ErrorData): Error {
  const e =
    data.name === 'ManifestError' ? new ManifestError(data.message) : new Error(data.message);
  if (e.name !== data.name) e.name = data.name;
  return e;
}
