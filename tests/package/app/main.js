// A page of an application that installed the package: the default agent takes 20 steps of a
// point, and says how far it got (for the test that loads this build in Chromium); with
// ?worker=1 its models run in the package's worker, which 'rlanimate/worker' brings.
import { AgentPool, canonicalRig, defaultModels } from 'rlanimate';
import 'rlanimate/worker';

const worker = new globalThis.URLSearchParams(globalThis.location.search).get('worker') === '1';
const pool = await AgentPool.load(defaultModels(), canonicalRig, { worker });
const agent = pool.agents[0];
const rest = Float64Array.from(agent.pose);
agent.point({ target: [0.8, 0.4, 1.5] });
for (let k = 0; k < 20; k++) await pool.step();
globalThis.rlanimateApp = {
  worker,
  fused: pool.fused,
  steps: agent.active?.t ?? null,
  moved: Math.max(...agent.pose.map((v, k) => Math.abs(v - rest[k]))),
};
