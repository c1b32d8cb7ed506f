/**
 * The tiny fixture agents (tests/fixtures/agent-tiny*): loading them, with edited manifests; and
 * replaying an export's parity vectors (theirs, or the shipped agent's).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { AgentPool, type PoolOptions } from '../../src/agent/pool.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import type { ModelReader } from '../../src/agent/sessions.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { setDelta } from '../../src/rig/pose.ts';
import { repoRoot } from '../support/helpers.ts';

export const tinyDir = join(repoRoot, 'tests/fixtures/agent-tiny');
export const singleStateDir = join(repoRoot, 'tests/fixtures/agent-tiny-single-state');

export const loadTiny = (options: PoolOptions = {}, dir = tinyDir) =>
  AgentPool.load(directoryReader(dir), rig, options);

/** A reader of `dir` whose agent.json is edited in memory (the model files are the real ones). */
export function editedReader(edit: (manifest: any) => void, dir = tinyDir): ModelReader {
  const m = JSON.parse(readFileSync(join(dir, 'agent.json'), 'utf8'));
  edit(m);
  const read = directoryReader(dir);
  return async (file) =>
    file === 'agent.json' ? new TextEncoder().encode(JSON.stringify(m)) : read(file);
}

/**
 * A stance unlike the rig's neutral, as a real idle is: the spine bent forward, the left knee
 * bent, the right arm hanging further out, the left index finger curled.
 */
export function idleStance(): Float64Array {
  const pose = Float64Array.from(rig.neutral);
  setDelta(rig, pose, rig.index('Spine1'), [0.15, 0, 0]);
  setDelta(rig, pose, rig.index('LeftUpLeg'), [-0.4, 0, 0]);
  setDelta(rig, pose, rig.index('LeftLeg'), [0.7, 0, 0]);
  setDelta(rig, pose, rig.index('RightArm'), [0, 0, -0.3]);
  setDelta(rig, pose, rig.index('LeftHandIndex2'), [0, 0, 0.6]);
  return pose;
}

export interface Parity {
  steps: number;
  objectives: number[][];
  conditions: number[][];
  noise: number[][];
  actions: number[][];
}

/** The largest difference from torch's actions over a parity fixture's steps, from its first start pose. */
export async function worstParityDiff(pool: AgentPool, parity: Parity): Promise<number> {
  pool.resetState(0, pool.conditionLayout.start(Float32Array.from(parity.conditions[0])));
  let worst = 0;
  for (let t = 0; t < parity.steps; t++) {
    const actions = await pool.stepObjectives(
      parity.objectives[t],
      parity.noise[t],
      parity.conditions[t],
    );
    for (let k = 0; k < 45; k++)
      worst = Math.max(worst, Math.abs(actions[k] - parity.actions[t][k]));
  }
  return worst;
}
