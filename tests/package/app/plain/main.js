// A page of an application that runs the models in its own thread and never imports
// 'rlanimate/worker': its build has no worker.
import { AgentPool, canonicalRig, defaultModels } from 'rlanimate';

const pool = await AgentPool.load(defaultModels(), canonicalRig);
pool.agents[0].point({ target: [0.8, 0.4, 1.5] });
await pool.step();
globalThis.rlanimateApp = { steps: pool.agents[0].active?.t ?? null };
