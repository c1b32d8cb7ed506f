/**
 * Scores an agent on clips: each clip's objective is portrayed by the agent, and the joint
 * positions it reaches are compared with the clip's (the same protocol as
 * training/rlanimate/evaluation.py).
 */
import type { AgentPool } from '../agent/pool.ts';
import type { Clip } from '../data/clip.ts';
import { clipPositions, positionsFromDescriptions } from '../data/clipPositions.ts';
import { pointingErrorDeg, score, smoothness, wristJerk } from '../metrics/index.ts';
import type { Rig } from '../rig/rig.ts';

export interface ClipScore {
  name: string;
  type: 'point' | 'wave';
  arm: 'left' | 'right';
  score: number;
  smoothness: number;
  jerk: number;
  pointingErrorDeg?: number;
}

/** Portrays every clip at once (one pool agent per clip) and scores each. */
export async function evaluateClips(
  pool: AgentPool,
  rig: Rig,
  clips: Clip[],
): Promise<ClipScore[]> {
  if (pool.agents.length < clips.length)
    throw new Error(`the pool has ${pool.agents.length} agents for ${clips.length} clips`);
  const traces: Float64Array[][] = clips.map(() => []);
  clips.forEach((clip, i) => {
    const l = clip.label;
    const frames = clip.rotations.length;
    const agent = pool.agents[i];
    if (l.type === 'point') agent.point({ target: l.target, arm: l.arm, frames });
    else agent.wave({ arm: l.arm, exaggeration: l.exaggeration, frames });
  });
  while (pool.agents.some((a) => a.busy)) {
    const stepping = pool.agents.map((a) => a.busy);
    await pool.step();
    stepping.forEach((was, i) => {
      if (was && i < clips.length) traces[i].push(Float64Array.from(pool.agents[i].description));
    });
  }
  return clips.map((clip, i) => {
    const gen = positionsFromDescriptions(traces[i]);
    const ref = clipPositions(rig, clip);
    const l = clip.label;
    const result: ClipScore = {
      name: clip.name,
      type: l.type,
      arm: l.arm,
      score: score(gen, ref),
      smoothness: smoothness(gen, ref),
      jerk: wristJerk(gen),
    };
    if (l.type === 'point') result.pointingErrorDeg = pointingErrorDeg(gen, l.target, l.arm);
    return result;
  });
}

export function meansByType(results: ClipScore[]): Record<string, Record<string, number>> {
  const out: Record<string, Record<string, number>> = {};
  for (const kind of ['wave', 'point', 'both']) {
    const rows = results.filter((r) => kind === 'both' || r.type === kind);
    if (rows.length === 0) continue;
    const mean = (f: (r: ClipScore) => number) => rows.reduce((s, r) => s + f(r), 0) / rows.length;
    out[kind] = {
      clips: rows.length,
      score: mean((r) => r.score),
      smoothness: mean((r) => r.smoothness),
      jerk: mean((r) => r.jerk),
    };
    const errors = rows
      .flatMap((r) => (r.pointingErrorDeg === undefined ? [] : [r.pointingErrorDeg]))
      .sort((a, b) => a - b);
    if (errors.length)
      out[kind].pointingErrorDegMedian =
        errors.length % 2
          ? errors[(errors.length - 1) / 2]
          : (errors[errors.length / 2 - 1] + errors[errors.length / 2]) / 2;
  }
  return out;
}
