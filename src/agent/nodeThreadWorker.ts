/**
 * The models' worker in Node: a worker_threads thread with the face of a Web Worker (the
 * Endpoint agent/workerEngine.ts talks to). The thread's first script gives the worker module the
 * `self` it expects (postMessage and onmessage over the thread's port) and, where the module is
 * TypeScript (this repository's src/), registers tsx. A thread that cannot start or that dies is
 * reported through onerror, never as an uncaught error: the host process lives on. The thread
 * keeps Node running only while a reply is awaited, as a pending in-thread call would.
 */
import type { Endpoint, FromWorker, ToWorker } from './workerProtocol.ts';

/** worker_threads, module and url, looked up at run time, so browsers never see them. */
function nodeModules() {
  const get = globalThis.process?.getBuiltinModule;
  if (!get) return null;
  return { threads: get('worker_threads'), module: get('module'), url: get('url') };
}

/** Whether this is Node (or a runtime with its modules), where the worker is a thread. */
export function workerIsThread(): boolean {
  return nodeModules() !== null;
}

/**
 * The worker module beside this one: the sources' inferenceWorker.ts, or the package's built
 * worker.js (dist/lib).
 */
export function threadScriptUrl(here: string): URL {
  return new URL(here.endsWith('.ts') ? './inferenceWorker.ts' : './worker.js', here);
}

// The worker's global scope is the thread's own global, as emscripten's threads make it (a
// module that looks for `self` finds the globals there). Messages that come before the worker
// module has set its onmessage wait for it, as a Web Worker's do. TypeScript sources load
// through tsx's require hook: Node 20's worker threads take no module hooks (--import,
// module.register).
const BOOT = `
const { parentPort, workerData } = require('worker_threads');
const waiting = [];
let handler = null;
const flush = () => { while (handler && waiting.length) handler({ data: waiting.shift() }); };
Object.defineProperty(globalThis, 'onmessage', {
  get: () => handler,
  set: (h) => { handler = h; queueMicrotask(flush); },
});
globalThis.postMessage = (m, t) => parentPort.postMessage(m, t);
globalThis.self = globalThis;
parentPort.on('message', (data) => { waiting.push(data); flush(); });
if (workerData.tsx) {
  require(workerData.tsx).register();
  require(workerData.path);
} else import(workerData.url);
`;

const REPLIES = new Set<FromWorker['type']>(['loaded', 'stepped', 'inferred', 'failed']);
const ASKS_REPLY = new Set<ToWorker['type']>(['load', 'step', 'infer']);

type Thread = InstanceType<typeof import('node:worker_threads').Worker>;

export class NodeThreadWorker implements Endpoint {
  onmessage: ((e: MessageEvent) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  private readonly thread: Thread;
  private awaited = 0;
  private ended = false;

  constructor(url: URL) {
    const node = nodeModules();
    if (!node) throw new Error('the models run in a worker thread in Node only');
    let tsx: string | null = null;
    if (url.pathname.endsWith('.ts')) {
      try {
        tsx = node.module.createRequire(import.meta.url).resolve('tsx/cjs/api');
      } catch {
        throw new Error(
          `the models' worker is TypeScript (${url.pathname}) and needs tsx to run: install tsx, or import the built package (dist/lib)`,
        );
      }
    }
    const workerData = { url: url.href, path: node.url.fileURLToPath(url), tsx };
    this.thread = new node.threads.Worker(BOOT, { eval: true, workerData });
    this.thread.unref();
    this.thread.on('message', (data: FromWorker) => {
      if (REPLIES.has(data?.type) && --this.awaited === 0) this.thread.unref();
      this.onmessage?.({ data } as MessageEvent);
    });
    this.thread.on('error', (e: Error) => this.report(e.message || String(e)));
    this.thread.on('exit', (code: number) => this.report(`its thread exited with code ${code}`));
  }

  postMessage(message: unknown, transfer: Transferable[] = []): void {
    if (ASKS_REPLY.has((message as ToWorker).type) && this.awaited++ === 0) this.thread.ref();
    this.thread.postMessage(message, transfer as never);
  }

  terminate(): void {
    this.ended = true;
    void this.thread.terminate();
  }

  /** The first failure, once: an error event is followed by the thread's exit. */
  private report(message: string): void {
    if (this.ended) return;
    this.ended = true;
    this.thread.unref();
    this.onerror?.({ message } as ErrorEvent);
  }
}
