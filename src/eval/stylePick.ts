/**
 * The style the agent portrays a clip in, chosen without a look at the clip's motion: a clip of
 * one of the agent's training styles (its provenance.styleGroup) in its own; any other in the
 * style of the training clip nearest it by objective; where that one's style is not the agent's
 * either (an agent trained on other clips), the agent's default style for the gesture.
 */
import type { Clip } from '../data/clip.ts';
import type { Rig } from '../rig/rig.ts';
import type { AgentPortrayer, AgentStyle } from './agentPortrayer.ts';
import { nearestByObjective } from './nearest.ts';

export interface StylePick {
  style: AgentStyle;
  from: 'own' | 'nearest' | 'default';
  /** The nearest training clip by objective, where the clip is not of a training style. */
  nearest?: string;
}

function styleNamed(
  agent: AgentPortrayer,
  clip: Clip,
  name: string | undefined,
): AgentStyle | null {
  return agent.styles.find((s) => s.name === name && s.type === clip.label.type) ?? null;
}

export function pickStyle(
  rig: Rig,
  agent: AgentPortrayer,
  clip: Clip,
  pool: readonly Clip[],
): StylePick {
  const own = styleNamed(agent, clip, clip.provenance?.styleGroup);
  if (own) return { style: own, from: 'own' };
  const near = nearestByObjective(rig, clip, pool);
  const borrowed = near && styleNamed(agent, clip, near.provenance?.styleGroup);
  if (borrowed) return { style: borrowed, from: 'nearest', nearest: near.name };
  const fallback = styleNamed(agent, clip, agent.defaultStyles[clip.label.type]);
  if (!fallback)
    throw new Error(`the agent has no ${clip.label.type} style to portray ${clip.name} in`);
  return { style: fallback, from: 'default', ...(near ? { nearest: near.name } : {}) };
}
