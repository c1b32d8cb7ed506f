/**
 * `import 'rlanimate/worker'`: the models' worker for `worker: true` in a browser. Imported once
 * by an application, it hands the pool this literal `new Worker(new URL(...))`, from which the
 * application's bundler (Vite) bundles the worker; an application that does not import it has
 * no worker in its build. Node needs no import: there the worker is a thread.
 */
import { setWorkerStarter } from './agent/workerStarter.ts';

setWorkerStarter(
  () => new Worker(new URL('./agent/inferenceWorker.ts', import.meta.url), { type: 'module' }),
);
