/** The models' worker of a pool loaded with `worker: true` (agent/workerEngine.ts starts it). */
import { serveInference } from './inferenceServer.ts';
import type { Endpoint } from './workerProtocol.ts';

serveInference(self as unknown as Endpoint);
