/**
 * How a browser starts the models' worker, set by the `rlanimate/worker` entry (src/worker.ts)
 * when an application imports it. The worker is a module of its own that an application's
 * bundler emits wherever it sees it started, so it lives behind that import: an application that
 * never runs `worker: true` in a browser never gets it in its build.
 */
import type { Endpoint } from './workerProtocol.ts';

let starter: (() => Endpoint) | null = null;

/** Makes `worker: true` in a browser start its worker with `start`. */
export function setWorkerStarter(start: () => Endpoint): void {
  starter = start;
}

/** The browser's worker starter, or null where the application has not imported `rlanimate/worker`. */
export function workerStarter(): (() => Endpoint) | null {
  return starter;
}
