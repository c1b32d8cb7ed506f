// Type-checked by tests/ts/package.test.ts against the installed package's declarations, as an
// application would, with TypeScript 5.0 and the repository's own.
import { AgentPool, MixamoBinding, canonicalRig, defaultModels, type GestureEnd } from 'rlanimate';
import { fingerErrorDeg, type PositionSequence, type TipSequence } from 'rlanimate/tools';
import { Scene } from 'three';
import 'rlanimate/worker';

export async function embed(scene: Scene): Promise<(dt: number) => Promise<void>> {
  const pool = await AgentPool.load(defaultModels(), canonicalRig, { aimCorrection: true });
  const agent = pool.agents[0];
  const binding = new MixamoBinding(canonicalRig, scene);
  agent.onEnd((e: GestureEnd) => console.log(e.gesture.type, e.frames));
  agent.point({ target: [0.8, 0.5, 1.5] });
  return async (dt) => {
    await pool.update(dt);
    binding.update(agent.displayPose);
  };
}

/** A portrayal's pointing error, with the metrics of rlanimate/tools. */
export function pointingError(x: PositionSequence, tips: TipSequence, target: number[]): number {
  return fingerErrorDeg(x, tips, target, 'right');
}
