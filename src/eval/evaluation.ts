/**
 * Where an agent stands on clips (docs/contract.md section 7): each clip's objective (its label:
 * the target or exaggeration, the arm, its length) portrayed from the clip's own first frame by
 * the agent, in the style picked for it (stylePick.ts) and, for a clip not of a training style,
 * in the style fitted to it; with `baselines`, beside the baselines of baselines.ts. Every
 * portrayal is scored against the clip on every metric (portrayalMetrics.ts).
 */
import type { Clip } from '../data/clip.ts';
import type { Rig } from '../rig/rig.ts';
import type { AgentPortrayer, FittedStyle } from './agentPortrayer.ts';
import {
  bestClipBaseline,
  firstFrameBaseline,
  nearestClipBaseline,
  proceduralBaseline,
  reaimedBaseline,
  type BaselineMotion,
} from './baselines.ts';
import { clipMotion } from './clipPosesCache.ts';
import type { Motion } from './motion.ts';
import { nearestByObjective, withMirrors } from './nearest.ts';
import { measurePortrayal, type PortrayalMetrics } from './portrayalMetrics.ts';
import { pickStyle, type StylePick } from './stylePick.ts';

/** The portrayals, in the order they are reported. */
export const PORTRAYALS = [
  'agent',
  'agent, style fitted to the clip',
  'nearest training clip',
  'nearest clip re-aimed',
  'procedural generator',
  'first frame held',
  'best training clip',
] as const;
export type PortrayalName = (typeof PORTRAYALS)[number];

export interface PortrayalResult extends PortrayalMetrics {
  /** The agent's portrayals: the style's name (a fitted style: the one its search began from). */
  style?: string;
  /** A fitted style: its portrayal's score as the fit measured it. */
  fitScore?: number;
  /** A baseline made from a training clip: that clip, and how it was changed. */
  source?: string;
  augmentation?: string;
}

export interface ClipEvaluation {
  name: string;
  type: 'point' | 'wave';
  arm: 'left' | 'right';
  frames: number;
  /** The style the agent portrayed the clip in, and why that one. */
  style: string;
  styleFrom: StylePick['from'];
  /** The nearest training clip by objective (none for a clip of a training style). */
  nearest?: string;
  results: Partial<Record<PortrayalName, PortrayalResult>>;
}

export interface EvaluationInput {
  rig: Rig;
  clips: readonly Clip[];
  /** The training clips: the candidates for the nearest clip and the ceiling (with their mirrors). */
  training: readonly Clip[];
  agent: AgentPortrayer;
  baselines: boolean;
}

export interface Evaluation {
  /** The portrayals made for at least one clip, in PORTRAYALS order. */
  portrayals: PortrayalName[];
  perClip: ClipEvaluation[];
}

export async function evaluate(input: EvaluationInput): Promise<Evaluation> {
  const { rig, clips, agent } = input;
  const pool = withMirrors(rig, input.training);
  const picks = clips.map((clip) => pickStyle(rig, agent, clip, pool));
  const references = clips.map((clip) => clipMotion(rig, clip));
  const made: Partial<Record<PortrayalName, BaselineMotion>>[] = clips.map(() => ({}));

  const portrayed = await agent.portray(
    clips.map((clip, i) => ({ clip, frames: clip.rotations.length, style: picks[i].style.vector })),
  );
  portrayed.forEach((motion, i) => (made[i].agent = { motion }));

  // An agent without a style input portrays a clip the same whatever style is fitted to it.
  const unseen = clips.flatMap((clip, i) =>
    !agent.takesStyle || picks[i].from === 'own' ? [] : [i],
  );
  const fits: FittedStyle[] = [];
  for (const i of unseen) fits.push(await agent.fitStyle(clips[i]));
  const fitted = unseen.length
    ? await agent.portray(
        unseen.map((i, k) => ({
          clip: clips[i],
          frames: clips[i].rotations.length,
          style: fits[k].vector,
        })),
      )
    : [];
  unseen.forEach((i, k) => (made[i]['agent, style fitted to the clip'] = { motion: fitted[k] }));

  if (input.baselines)
    clips.forEach((clip, i) =>
      Object.assign(made[i], baselinesFor(rig, clip, pool, references[i])),
    );

  const perClip = clips.map((clip, i): ClipEvaluation => {
    const pick = picks[i];
    const results: ClipEvaluation['results'] = {};
    for (const name of PORTRAYALS) {
      const m = made[i][name];
      if (!m) continue;
      results[name] = {
        ...measurePortrayal(rig, m.motion, references[i], clip.label),
        ...(m.source ? { source: m.source } : {}),
        ...(m.augmentation ? { augmentation: m.augmentation } : {}),
      };
    }
    results.agent!.style = pick.style.name;
    const k = unseen.indexOf(i);
    if (k >= 0)
      Object.assign(results['agent, style fitted to the clip']!, {
        style: fits[k].nearest,
        fitScore: fits[k].score,
      });
    return {
      name: clip.name,
      type: clip.label.type,
      arm: clip.label.arm,
      frames: clip.rotations.length,
      style: pick.style.name,
      styleFrom: pick.from,
      ...(pick.nearest ? { nearest: pick.nearest } : {}),
      results,
    };
  });
  const portrayals = PORTRAYALS.filter((p) => perClip.some((c) => c.results[p]));
  return { portrayals, perClip };
}

/** The baselines of one clip (those of a training clip only where it has a candidate). */
function baselinesFor(
  rig: Rig,
  clip: Clip,
  pool: readonly Clip[],
  reference: Motion,
): Partial<Record<PortrayalName, BaselineMotion>> {
  const frames = clip.rotations.length;
  const out: Partial<Record<PortrayalName, BaselineMotion>> = {};
  const nearest = nearestByObjective(rig, clip, pool);
  if (nearest) {
    out['nearest training clip'] = nearestClipBaseline(rig, nearest, frames);
    out['nearest clip re-aimed'] = reaimedBaseline(rig, clip, nearest, frames);
  }
  out['procedural generator'] = proceduralBaseline(rig, clip, frames);
  out['first frame held'] = firstFrameBaseline(rig, clip, frames);
  const best = bestClipBaseline(rig, clip, pool, reference);
  if (best) out['best training clip'] = best;
  return out;
}
