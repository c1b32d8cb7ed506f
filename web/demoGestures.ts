/**
 * The demo's gestures: pointing every character at a point in the scene, waving, replaying a
 * clip beside a ghost of it; and, as character 0's gesture ends, its results for the panel.
 */
import { Vector3 } from 'three';
import {
  canonicalRig as rig,
  toHeadingFrame,
  type Arm,
  type Clip,
  type Gesture,
} from '../src/index.ts';
import {
  SG_WINDOW,
  apexFrame,
  jitterMm,
  positionsFromDescriptions,
  proceduralDataset,
} from '../src/tools.ts';
import { gesturer } from './demoCharacters.ts';
import { $, type DemoState, type GestureResult } from './demoState.ts';
import { status } from './panel.ts';
import { readableStyle } from './stylePicker.ts';

export const duration = () => Number(($('duration') as HTMLInputElement).value);
export const exaggeration = () => Number(($('exaggeration') as HTMLInputElement).value);

function framesFor(demo: DemoState, type: 'point' | 'wave'): number {
  return Math.max(12, Math.round(demo.pool!.defaultFrames[type] * duration()));
}

/** A new gesture of character 0: the previous one's results leave the panel. */
function beginReadout(demo: DemoState): void {
  demo.lastResult = null;
  demo.panel.setPointing(null);
  demo.panel.setJitter(null);
}

export function pointAt(demo: DemoState, x: number, y: number, z: number): string | null {
  if (!demo.pool) return 'the agent is not loaded yet';
  const world = new Vector3(x, y, z);
  if (![x, y, z].every(Number.isFinite)) {
    status('That target is not a point in the scene.', true);
    return 'target must be three finite numbers';
  }
  const { marker } = demo.stage;
  marker.position.copy(world);
  marker.visible = true;
  const choice = ($('arm') as HTMLSelectElement).value;
  const style = demo.pickers.point.value;
  // Held until "Hold" is unticked, following the marker wherever it is dragged.
  const hold = ($('hold') as HTMLInputElement).checked;
  const messages: string[] = [];
  for (const c of demo.characters) {
    try {
      const g = gesturer(demo, c).point({
        target: hold ? () => c.toAgentFrame(marker.position) : c.toAgentFrame(world),
        hold: hold ? 'until-release' : undefined,
        arm: choice === 'auto' ? undefined : (choice as Arm),
        turn: true, // a click behind the character, or far to its side, is turned to first
        frames: framesFor(demo, 'point'),
        style,
      });
      demo.traces[c.agentIndex] = [];
      if (c.agentIndex === 0) {
        beginReadout(demo);
        demo.probe.begin(world, g.arm);
      }
    } catch (e) {
      messages.push((e as Error).message);
    }
  }
  if (messages.length) status(messages[0], true);
  else
    status(
      `Pointing at (${x.toFixed(2)}, ${y.toFixed(2)}, ${z.toFixed(2)}) in the style ${readableStyle(style ?? 'default')}` +
        (hold ? ', holding: drag the marker, untick Hold to let go.' : '.'),
    );
  return messages[0] ?? null;
}

export function wave(demo: DemoState, arm: Arm, e = exaggeration()): string | null {
  if (!demo.pool) return 'the agent is not loaded yet';
  const style = demo.pickers.wave.value;
  try {
    for (const c of demo.characters) {
      gesturer(demo, c).wave({ arm, exaggeration: e, frames: framesFor(demo, 'wave'), style });
      demo.traces[c.agentIndex] = [];
    }
    beginReadout(demo);
    demo.probe.clear();
    status(
      `Waving with the ${arm} arm, exaggeration ${e.toFixed(2)}, in the style ${readableStyle(style ?? 'default')}.`,
    );
    return null;
  } catch (err) {
    status((err as Error).message, true);
    return (err as Error).message;
  }
}

export function onGestureEnd(
  demo: DemoState,
  index: number,
  e: { gesture: Gesture; frames: number; interrupted: boolean },
): void {
  if (index !== 0) return;
  demo.replay.ended(e.gesture);
  const seq = positionsFromDescriptions(demo.traces[0]);
  const g = e.gesture;
  const result: GestureResult = {
    type: g.type,
    arm: g.arm,
    frames: e.frames,
    interrupted: e.interrupted,
  };
  if (seq.frames >= SG_WINDOW) result.jitterMm = jitterMm(seq);
  if (g.type === 'point' && !e.interrupted && seq.frames > 0) {
    result.target = Array.from(g.target) as [number, number, number];
    // traces[0][k] is the pose after step k + 1.
    const finger = demo.probe.measure(apexFrame(seq, g.arm) + 1);
    if (finger) {
      result.finger = finger;
      result.fingerErrorDeg = finger.deg;
    }
  }
  demo.lastResult = result;
  demo.panel.setPointing(result.fingerErrorDeg ?? null);
  demo.panel.setJitter(result.jitterMm ?? null);
}

/** Replays a clip's objective beside a ghost of it: a held-out procedural clip, or `given`. */
export async function startReplay(demo: DemoState, given?: Clip, style?: string): Promise<void> {
  if (!demo.pool) return;
  let clip = given;
  if (!clip) {
    status('Generating the held-out clips…', false, true);
    await new Promise((r) => setTimeout(r, 0));
    const test = proceduralDataset(rig, 1).test;
    clip = test[Math.floor(Math.random() * test.length)];
  }
  const g = demo.replay.start(clip);
  const agent = gesturer(demo, demo.characters[0]);
  const { arm, frames, startPose } = g;
  // The clip's target is in its character's own frame: from the way the agent faces now.
  const heading = demo.pool.agents[demo.characters[0].agentIndex].heading;
  const started =
    g.type === 'point'
      ? agent.point({ target: toHeadingFrame(g.target, -heading), arm, frames, startPose, style })
      : agent.wave({ exaggeration: g.exaggeration, arm, frames, startPose, style });
  demo.replay.follow(started);
  demo.traces[0] = [];
  beginReadout(demo);
  demo.probe.clear(); // a replay's target is the clip's, not a point in the scene
  if (!given) status(`Replaying ${clip.name}: the ghost on the left is the reference.`);
}
