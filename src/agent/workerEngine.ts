/**
 * The page's side of a pool loaded with `worker: true`: the models run in a Web Worker
 * (agent/inferenceWorker.ts) and this engine stands in for them. A step is one message each
 * way for the whole pool: the step's plan (agent/stepBatch.ts) out, the rows' poses back in
 * transferred buffers, so the page's thread pays for the plan and the copies alone. The worker
 * answers in order, so replies are matched to requests first in, first out.
 */
import type { Rig } from '../rig/rig.ts';
import { checkManifest, type AgentManifest } from './manifest.ts';
import { NodeThreadWorker, threadScriptUrl, workerIsThread } from './nodeThreadWorker.ts';
import type { ModelReader } from './sessions.ts';
import { buffersOf, type BatchWriter, type StepOutput } from './stepBatch.ts';
import type { CoreOptions, StepEngine } from './stepCore.ts';
import { workerStarter } from './workerStarter.ts';
import {
  errorData,
  errorFrom,
  rigData,
  type Endpoint,
  type FromWorker,
  type ToWorker,
} from './workerProtocol.ts';

interface Pending {
  resolve: (m: FromWorker) => void;
  reject: (e: Error) => void;
}

/**
 * A new models' worker. In Node it is a thread of its own (agent/nodeThreadWorker.ts), whatever
 * global Worker is there: onnxruntime-web sets worker_threads' as one once a session exists,
 * which cannot run a Web Worker's module. Elsewhere it is the Web Worker that the
 * `rlanimate/worker` entry starts (agent/workerStarter.ts), where the application imported it.
 */
function openWorker(): Endpoint {
  if (workerIsThread()) return new NodeThreadWorker(threadScriptUrl(import.meta.url));
  if (typeof Worker === 'undefined')
    throw new Error(
      "worker: true runs the models in a Web Worker, and there is no Worker here: leave 'worker' unset to run them in this thread",
    );
  const start = workerStarter();
  if (!start)
    throw new Error(
      "worker: true in a browser runs the package's models' worker, which the application imports once: add import 'rlanimate/worker' (so that its bundler emits the worker), or leave 'worker' unset to run the models in this thread",
    );
  return start();
}

class WorkerEngine implements StepEngine {
  private readonly pending: Pending[] = [];
  fused = false;
  movingJoints: Int32Array = new Int32Array(0);
  private agentJson: string | null = null;
  private closed: Error | null = null;

  constructor(
    private readonly port: Endpoint,
    private readonly read: ModelReader,
  ) {
    port.onmessage = (e) => this.receive(e.data as FromWorker);
    port.onerror = (e) => {
      e.preventDefault?.();
      this.fail(
        new Error(
          `the models' worker failed (${e.message || 'it could not start'}): leave 'worker' unset to run the models in this thread`,
        ),
      );
    };
  }

  async load(rig: Rig, options: CoreOptions): Promise<AgentManifest> {
    const loaded = await this.request({ type: 'load', rig: rigData(rig), options });
    if (loaded.type !== 'loaded') throw new Error(`the models' worker answered ${loaded.type}`);
    this.fused = loaded.fused;
    this.movingJoints = loaded.movingJoints;
    // The worker checked the same text: this only makes the page's copy.
    return checkManifest(JSON.parse(this.agentJson!), rig);
  }

  async run(batch: BatchWriter): Promise<StepOutput> {
    const plan = batch.detach();
    const m = await this.request({ type: 'step', batch: plan }, buffersOf(plan));
    if (m.type !== 'stepped') throw new Error(`the models' worker answered ${m.type}`);
    return m.out;
  }

  reset(row: number, start: Float32Array): void {
    this.post({ type: 'reset', row, start: start.slice() });
  }

  async inferOnly(): Promise<void> {
    await this.request({ type: 'infer' });
  }

  dispose(): void {
    this.fail(new Error('the pool was disposed'));
    if (this.port.terminate) this.port.terminate();
    else this.port.close?.();
  }

  private post(m: ToWorker, transfer: Transferable[] = []): void {
    if (this.closed) throw this.closed;
    this.port.postMessage(m, transfer);
  }

  private request(m: ToWorker, transfer?: Transferable[]): Promise<FromWorker> {
    return new Promise((resolve, reject) => {
      this.post(m, transfer);
      this.pending.push({ resolve, reject });
    });
  }

  private fail(error: Error): void {
    this.closed ??= error;
    for (const p of this.pending.splice(0)) p.reject(error);
  }

  private receive(m: FromWorker): void {
    if (m.type === 'read') return void this.serve(m.id, m.file);
    const p = this.pending.shift();
    if (!p) return;
    if (m.type === 'failed') p.reject(errorFrom(m.error));
    else p.resolve(m);
  }

  /** A file the worker's load asks for, read here with the caller's reader (copied, not transferred: the reader may keep it). */
  private async serve(id: number, file: string): Promise<void> {
    try {
      const bytes = await this.read(file);
      if (file === 'agent.json') this.agentJson = new TextDecoder().decode(bytes);
      this.post({ type: 'file', id, bytes, error: null });
    } catch (e) {
      this.post({ type: 'file', id, bytes: null, error: errorData(e) });
    }
  }
}

/**
 * Starts a worker (or uses `endpoint`, the worker's side served elsewhere: tests serve it in
 * Node) and loads the models in it; resolves with the engine and the checked manifest.
 */
export async function loadWorkerEngine(
  read: ModelReader,
  rig: Rig,
  options: CoreOptions,
  endpoint?: Endpoint,
): Promise<{ engine: StepEngine; manifest: AgentManifest }> {
  const engine = new WorkerEngine(endpoint ?? openWorker(), read);
  try {
    return { engine, manifest: await engine.load(rig, options) };
  } catch (e) {
    engine.dispose();
    throw e;
  }
}
