/**
 * The RLAnimate demo: the characters idle (a procedural breathing idle, or a Mixamo idle clip)
 * and gesture over it; click to point, wave with either arm, in any of the agent's styles or in
 * the style of an imported Mixamo clip; vary exaggeration and duration; replay a held-out clip
 * beside a ghost of its reference; load a Mixamo character; watch the metrics, the finger error
 * measured on the character's own bones. Exposes `window.rlanimateDemo` for automation.
 */
import {
  AgentPool,
  canonicalRig as rig,
  readManifest,
  restPoseOf,
  type Arm,
} from '../src/index.ts';
import '../src/worker.ts'; // worker: true (?worker=1)
import { fetchCharacter } from './characters.ts';
import { enableGestures, wireUi } from './controls.ts';
import { addCharacter, replaceCharacter, useIdle } from './demoCharacters.ts';
import { onGestureEnd, pointAt, wave } from './demoGestures.ts';
import { MAX_CHARACTERS, createDemoState } from './demoState.ts';
import { fetchIdle, proceduralIdle } from './idle.ts';
import { status } from './panel.ts';
import { RenderLoop } from './renderLoop.ts';

const params = new URLSearchParams(location.search);
// ?aim=learned shows the models' own pointing, without the last-degrees IK correction.
const demo = createDemoState(params.get('models') ?? './models/', params.get('aim') !== 'learned');
const loop = new RenderLoop(demo);

/** Settles a promise into a value or an error, so a rejection waits, handled, until it is read. */
const settle = <T>(p: Promise<T> | null) =>
  p?.then(
    (value) => ({ value, error: null }),
    (error: Error) => ({ value: null, error }),
  ) ?? null;

async function main(): Promise<void> {
  wireUi(demo);
  loop.start();
  const characterUrl = params.get('character');
  const idleUrl = params.get('idle');
  const loadingCharacter = settle(
    characterUrl ? fetchCharacter(characterUrl, demo.stage.renderer) : null,
  );
  const loadingIdle = settle(idleUrl ? fetchIdle(rig, idleUrl) : null);
  const problems: string[] = [];
  // agent.json before the ONNX files: the characters stand in its rest pose from their first
  // frame, and idle around it while the models load.
  let restPose: Float64Array;
  try {
    restPose = restPoseOf(await readManifest(demo.read, rig), rig);
  } catch (e) {
    demo.phase = 'failed';
    problems.push(`The agent could not be loaded: ${(e as Error).message}`);
    restPose = Float64Array.from(rig.neutral);
  }
  useIdle(demo, proceduralIdle(rig, restPose));
  addCharacter(demo);
  const character = await loadingCharacter;
  if (character?.error) problems.push(character.error.message);
  else if (character?.value) {
    try {
      replaceCharacter(demo, 0, character.value, characterUrl!);
    } catch (e) {
      problems.push((e as Error).message);
    }
  }
  const idleClip = await loadingIdle;
  if (idleClip?.error) problems.push(idleClip.error.message);
  else if (idleClip?.value) useIdle(demo, idleClip.value);
  if (demo.phase === 'failed') return status(problems.join(' '), true);
  status("Loading the agent's models (the character idles meanwhile)…", false, true);
  let ready: AgentPool;
  try {
    ready = await AgentPool.load(demo.read, rig, {
      size: MAX_CHARACTERS,
      aimCorrection: demo.aimCorrection,
      // ?worker=1 runs the models in a Web Worker.
      worker: params.get('worker') === '1',
    });
  } catch (e) {
    demo.phase = 'failed';
    problems.unshift(`The agent could not be loaded: ${(e as Error).message}`);
    return status(problems.join(' '), true);
  }
  demo.pool = ready;
  ready.agents.forEach((a, i) => a.onEnd((e) => onGestureEnd(demo, i, e)));
  ready.onStep(loop.recordStep);
  for (const c of demo.characters) c.attach(ready.agents[c.agentIndex], demo.aimCorrection);
  const m = ready.manifest;
  const trainedOn = m.training.source ?? m.training.data;
  const clips = new Map(m.styles.map((s) => [s.name, s.clips?.length ?? 0]));
  for (const picker of Object.values(demo.pickers))
    picker.fill(ready.styles, m.defaultStyles[picker.type], clips);
  enableGestures(true);
  demo.phase = 'ready';
  status(
    `Agent loaded (${m.variant}, ${m.styles.length} styles${trainedOn ? `, trained on ${trainedOn}` : ''}). Click to point.` +
      (problems.length ? ' ' + problems.join(' ') : ''),
    problems.length > 0,
  );
}

declare global {
  interface Window {
    rlanimateDemo: unknown;
  }
}

window.rlanimateDemo = {
  scene: demo.stage.scene,
  camera: demo.stage.camera,
  characters: demo.characters,
  get agent() {
    return demo.pool;
  },
  pointAt: (x: number, y: number, z: number) => pointAt(demo, x, y, z),
  wave: (arm: Arm, e?: number) => wave(demo, arm, e),
  get lastResult() {
    return demo.lastResult;
  },
  get ready() {
    return demo.pool !== null;
  },
  /** 'loading', 'ready' or 'failed'. */
  get phase() {
    return demo.phase;
  },
  /** Frames drawn so far. */
  get frame() {
    return demo.frame;
  },
  /** The display time (requestAnimationFrame's, ms) of the last frame drawn. */
  get frameMs() {
    return demo.frameMs;
  },
};

void main();
