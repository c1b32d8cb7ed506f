/** The models' worker of a pool loaded with `worker: true` (src/worker.ts starts it in a browser). */
import { serveInference } from './inferenceServer.ts';
import type { Endpoint } from './workerProtocol.ts';

serveInference(self as unknown as Endpoint);
