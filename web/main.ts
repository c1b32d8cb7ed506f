/**
 * The RLAnimate demo: click to point, wave with either arm, vary exaggeration and duration,
 * replay a held-out clip beside a ghost of its reference, load a Mixamo character, and watch
 * the metrics. Exposes `window.rlanimateDemo` for automation.
 */
import { Group, Raycaster, Vector2, Vector3 } from 'three';
import { AgentPool, urlReader, type GestureAgent } from '../src/agent/index.ts';
import { clipPoses, type Clip } from '../src/data/clip.ts';
import { proceduralDataset } from '../src/data/dataset.ts';
import { jitterMm, pointingErrorDeg, score, smoothness, SG_WINDOW } from '../src/metrics/index.ts';
import { canonicalRig as rig, describeLocalPose } from '../src/rig/index.ts';
import { positionsFromDescriptions } from '../src/data/clipPositions.ts';
import { importFile } from '../src/import/importFile.ts';
import type { Arm } from '../src/rig/objective.ts';
import { Character, fetchCharacter, mannequinModel, parseCharacter } from './characters.ts';
import { MetricsPanel, status } from './panel.ts';
import { createStage } from './scene.ts';

const MAX_CHARACTERS = 4;
const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;

interface GestureResult {
  type: 'point' | 'wave';
  arm: Arm;
  frames: number;
  target?: [number, number, number];
  pointingErrorDeg?: number;
  jitterMm?: number;
  interrupted: boolean;
}

const stage = createStage($('view'));
const panel = new MetricsPanel();
const characters: Character[] = [];
const traces: Float64Array[][] = [];
let pool: AgentPool | null = null;
let lastResult: GestureResult | null = null;
let replay: {
  clip: Clip;
  ghost: Character;
  poses: Float64Array[];
  frame: number;
  reference: Float64Array[];
  generated: Float64Array[];
} | null = null;

function addCharacter(model = mannequinModel(rig), label = 'mannequin'): Character {
  const index = characters.length;
  const holder = new Group();
  holder.position.set(index * 1.1 * (index % 2 ? -1 : 1), 0, -0.3 * index);
  stage.scene.add(holder);
  const c = new Character(rig, holder, model, index, label);
  characters.push(c);
  traces.push([]);
  return c;
}

function replaceCharacter(
  index: number,
  model: Group | import('three').Object3D,
  label: string,
): void {
  const old = characters[index];
  const c = new Character(rig, old.holder, model, index, label);
  old.holder.remove(old.model);
  characters[index] = c;
}

const duration = () => Number(($('duration') as HTMLInputElement).value);
const exaggeration = () => Number(($('exaggeration') as HTMLInputElement).value);

function framesFor(type: 'point' | 'wave'): number {
  return Math.max(12, Math.round(pool!.defaultFrames[type] * duration()));
}

function pointAt(x: number, y: number, z: number): GestureResult[] | string {
  if (!pool) return 'the agent is not loaded yet';
  const world = new Vector3(x, y, z);
  if (![x, y, z].every(Number.isFinite)) {
    status('That target is not a point in the scene.', true);
    return 'target must be three finite numbers';
  }
  stage.marker.position.copy(world);
  stage.marker.visible = true;
  const choice = ($('arm') as HTMLSelectElement).value;
  const messages: string[] = [];
  characters.forEach((c) => {
    const target = c.toAgentFrame(world);
    try {
      pool!.agents[c.agentIndex].point({
        target,
        arm: choice === 'auto' ? undefined : (choice as Arm),
        frames: framesFor('point'),
      });
      traces[c.agentIndex] = [];
    } catch (e) {
      messages.push((e as Error).message);
    }
  });
  if (messages.length) status(messages[0], true);
  else status(`Pointing at (${x.toFixed(2)}, ${y.toFixed(2)}, ${z.toFixed(2)}).`);
  return messages[0] ?? [];
}

function wave(arm: Arm, e = exaggeration()): string | null {
  if (!pool) return 'the agent is not loaded yet';
  try {
    for (const c of characters) {
      pool.agents[c.agentIndex].wave({ arm, exaggeration: e, frames: framesFor('wave') });
      traces[c.agentIndex] = [];
    }
    status(`Waving with the ${arm} arm, exaggeration ${e.toFixed(2)}.`);
    return null;
  } catch (err) {
    status((err as Error).message, true);
    return (err as Error).message;
  }
}

function onGestureEnd(
  index: number,
  e: {
    gesture: { type: 'point' | 'wave'; arm: Arm; target?: ArrayLike<number> };
    frames: number;
    interrupted: boolean;
  },
): void {
  const seq = positionsFromDescriptions(traces[index]);
  const result: GestureResult = {
    type: e.gesture.type,
    arm: e.gesture.arm,
    frames: e.frames,
    interrupted: e.interrupted,
  };
  if (seq.frames >= SG_WINDOW) result.jitterMm = jitterMm(seq);
  if (e.gesture.type === 'point' && e.gesture.target && seq.frames > 0) {
    result.target = Array.from(e.gesture.target) as [number, number, number];
    result.pointingErrorDeg = pointingErrorDeg(seq, e.gesture.target, e.gesture.arm);
  }
  if (index === 0) {
    lastResult = result;
    panel.setPointing(result.pointingErrorDeg ?? null);
    panel.setJitter(result.jitterMm ?? null);
  }
}

/** Replays a clip's objective beside a ghost of it: a held-out procedural clip, or `given`. */
async function startReplay(given?: Clip): Promise<void> {
  if (!pool) return;
  let clip = given;
  if (!clip) {
    status('Generating the held-out clips…');
    await new Promise((r) => setTimeout(r, 0));
    const test = proceduralDataset(rig, 1).test;
    clip = test[Math.floor(Math.random() * test.length)];
  }
  if (replay) stage.scene.remove(replay.ghost.holder);
  const holder = new Group();
  holder.position.set(-1.1, 0, 0);
  stage.scene.add(holder);
  const ghost = new Character(rig, holder, mannequinModel(rig, 0x9fe0ff, 0.35), -1, 'reference');
  const poses = clipPoses(rig, clip, clip.name);
  const l = clip.label;
  const agent = pool.agents[0];
  if (l.type === 'point') agent.point({ target: l.target, arm: l.arm, frames: poses.length });
  else agent.wave({ arm: l.arm, exaggeration: l.exaggeration, frames: poses.length });
  traces[0] = [];
  replay = { clip, ghost, poses, frame: 0, reference: [], generated: [] };
  status(`Replaying ${clip.name}: the ghost on the left is the reference.`);
}

/** Imports a Mixamo clip in the browser (the same importer as `rlanimate import`) and replays it. */
async function importMotion(file: File): Promise<void> {
  try {
    status(`Importing ${file.name}…`);
    const imported = await importFile(rig, new Uint8Array(await file.arrayBuffer()), file.name);
    const l = imported.clip.label;
    const what =
      l.type === 'point'
        ? `pointing, ${l.arm} arm, target [${l.target.map((v) => v.toFixed(2)).join(', ')}]`
        : `waving, ${l.arm} arm`;
    await startReplay(imported.clip);
    status(
      `Imported ${file.name} (${what}, ${l.frames} frames${imported.flags.length ? '; ' + imported.flags.map((f) => f.reason).join('; ') : ''}): the ghost on the left is the clip.`,
    );
  } catch (e) {
    status(`${file.name} could not be imported: ${(e as Error).message}`, true);
  }
}

function updateReplay(): void {
  if (!replay || replay.frame >= replay.poses.length) return;
  const pose = replay.poses[replay.frame++];
  replay.ghost.update(pose);
  replay.reference.push(Float64Array.from(describeLocalPose(rig, pose)));
  replay.generated.push(Float64Array.from(pool!.agents[0].description));
  const gen = positionsFromDescriptions(replay.generated),
    ref = positionsFromDescriptions(replay.reference);
  panel.setReplay(score(gen, ref), gen.frames >= SG_WINDOW ? smoothness(gen, ref) : null);
}

let last = performance.now();
let handSpeed = 0;
let steppedSinceFrame = false;

/** After each agent step: the traces the metrics read, the hand's speed, and the replay. */
function recordStep(stepped: readonly GestureAgent[]): void {
  for (const c of characters) {
    const a = pool!.agents[c.agentIndex];
    if (stepped.includes(a)) traces[c.agentIndex].push(Float64Array.from(a.description));
  }
  const t = traces[0];
  const n = t.length;
  handSpeed =
    n > 1
      ? Math.hypot(
          t[n - 1][21] - t[n - 2][21],
          t[n - 1][22] - t[n - 2][22],
          t[n - 1][23] - t[n - 2][23],
        ) * rig.fps
      : 0;
  steppedSinceFrame = true;
  updateReplay();
}

async function tick(now: number): Promise<void> {
  const delta = Math.max(0, now - last) / 1000; // a frame's timestamp may precede the last reading
  last = now;
  if (pool) {
    // The agents step at 30 Hz whatever the display's rate; the characters show the poses
    // interpolated between steps.
    const t0 = performance.now();
    const steps = await pool.update(delta);
    if (steps > 0 && steppedSinceFrame)
      panel.recordStep((performance.now() - t0) / steps, handSpeed);
    steppedSinceFrame = false;
    for (const c of characters) c.update(pool.agents[c.agentIndex].displayPose);
  }
  panel.render();
  stage.controls.update();
  stage.renderer.render(stage.scene, stage.camera);
  requestAnimationFrame(tick);
}

function wireUi(): void {
  const raycaster = new Raycaster();
  const ndc = new Vector2();
  let down: [number, number] | null = null;
  const canvas = stage.renderer.domElement;
  canvas.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
  canvas.addEventListener('pointerup', (e) => {
    // A drag orbits the camera; only a click places a target.
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 5) return;
    const r = canvas.getBoundingClientRect();
    ndc.set(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, stage.camera);
    const hit = raycaster.intersectObjects(stage.pickable, false)[0];
    if (hit) pointAt(hit.point.x, hit.point.y, hit.point.z);
  });
  $('wave-left').addEventListener('click', () => wave('left'));
  $('wave-right').addEventListener('click', () => wave('right'));
  $('replay').addEventListener('click', () => void startReplay());
  $('add-character').addEventListener('click', () => {
    if (characters.length >= MAX_CHARACTERS)
      return status(`At most ${MAX_CHARACTERS} characters.`, true);
    addCharacter();
  });
  const show = (id: string, text: () => string) =>
    $(id).addEventListener('input', () => ($(`${id}-value`).textContent = text()));
  show('exaggeration', () => exaggeration().toFixed(2));
  show('duration', () => `${duration().toFixed(2)}×`);
  const load = async (file: File) => {
    try {
      replaceCharacter(0, await parseCharacter(await file.arrayBuffer(), file.name), file.name);
      status(`Loaded ${file.name}.`);
    } catch (e) {
      status((e as Error).message, true);
    }
  };
  $('motion-file').addEventListener('change', (e) => {
    const f = (e.target as HTMLInputElement).files?.[0];
    if (f) void importMotion(f);
  });
  $('character-file').addEventListener('change', (e) => {
    const f = (e.target as HTMLInputElement).files?.[0];
    if (f) void load(f);
  });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => {
    e.preventDefault();
    const f = e.dataTransfer?.files[0];
    if (f) void load(f);
  });
}

async function main(): Promise<void> {
  addCharacter();
  wireUi();
  requestAnimationFrame(tick);
  const params = new URLSearchParams(location.search);
  const characterUrl = params.get('character');
  if (characterUrl) {
    try {
      replaceCharacter(0, await fetchCharacter(characterUrl), characterUrl);
    } catch (e) {
      status((e as Error).message, true);
    }
  }
  try {
    pool = await AgentPool.load(urlReader(params.get('models') ?? './models/'), rig, {
      size: MAX_CHARACTERS,
      // ?aim=learned shows the models' own pointing, without the last-degrees IK correction.
      aimCorrection: params.get('aim') !== 'learned',
    });
    pool.agents.forEach((a, i) => a.onEnd((e) => onGestureEnd(i, e)));
    pool.onStep(recordStep);
    const m = pool.manifest;
    status(
      `Agent loaded (${m.variant}, trained on ${String(m.training.source ?? 'unknown data')}). Click to point.`,
    );
  } catch (e) {
    status(`The agent could not be loaded: ${(e as Error).message}`, true);
  }
}

declare global {
  interface Window {
    rlanimateDemo: unknown;
  }
}

window.rlanimateDemo = {
  scene: stage.scene,
  camera: stage.camera,
  characters,
  get agent() {
    return pool;
  },
  pointAt,
  wave,
  get lastResult() {
    return lastResult;
  },
  get ready() {
    return pool !== null;
  },
};

void main();
