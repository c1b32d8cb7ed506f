/**
 * The agent as the evaluation sees it: its styles, a batch of portrayals of clips' objectives
 * from their first frames, and the style fitted to a clip. The one place the evaluation touches
 * the runtime (agent/batchPortrayer.ts, agent/fitStyle.ts).
 */
import { portrayBatch } from '../agent/batchPortrayer.ts';
import { fitStyle } from '../agent/fitStyle.ts';
import type { AgentModels } from '../agent/sessions.ts';
import type { GestureType } from '../agent/styles.ts';
import type { Clip } from '../data/clip.ts';
import type { Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { posesOf } from './clipPosesCache.ts';
import type { Motion } from './motion.ts';

export interface AgentStyle {
  name: string;
  type: GestureType;
  vector: ArrayLike<number>;
}

/** One portrayal: the clip's objective at `frames` frames, from its first frame, in a style. */
export interface ClipPortrayalRequest {
  clip: Clip;
  frames: number;
  style: ArrayLike<number>;
}

export interface FittedStyle {
  vector: ArrayLike<number>;
  /** The fitted portrayal's score against the clip, as the fit measured it. */
  score: number;
  /** The agent's style the fit started from (the best of them on the clip). */
  nearest: string;
}

export interface AgentPortrayer {
  styles: readonly AgentStyle[];
  defaultStyles: Partial<Record<GestureType, string>>;
  /** Whether the agent has a style input, so that a style can be fitted to a clip. */
  takesStyle: boolean;
  portray(requests: readonly ClipPortrayalRequest[]): Promise<Motion[]>;
  fitStyle(clip: Clip): Promise<FittedStyle>;
}

export function clipGesture(clip: Clip): Gesture {
  const l = clip.label;
  return l.type === 'point'
    ? { type: 'point', target: l.target, arm: l.arm }
    : { type: 'wave', exaggeration: l.exaggeration, arm: l.arm };
}

/** The portrayer of loaded models (deterministic: zero noise, the Beta's mean, no aim correction). */
export function modelPortrayer(models: AgentModels, rig: Rig): AgentPortrayer {
  const m = models.manifest;
  return {
    styles: m.styles,
    defaultStyles: m.defaultStyles,
    takesStyle: m.sizes.style > 0,
    async portray(requests) {
      const done = await portrayBatch(
        models,
        rig,
        requests.map((r) => ({
          gesture: clipGesture(r.clip),
          frames: r.frames,
          style: r.style,
          startPose: posesOf(rig, r.clip)[0],
        })),
        { poses: false },
      );
      return done.map((p) => ({ positions: p.positions, tips: p.tips }));
    },
    async fitStyle(clip) {
      const fit = await fitStyle(models, rig, clip);
      return { vector: fit.vector, score: fit.score, nearest: fit.nearest };
    },
  };
}
