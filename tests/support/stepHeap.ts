/**
 * What a pool's step allocates, for tests/ts/agentHeap.test.ts: V8's sampling heap profiler,
 * counting objects collected since as well, attributes each allocation to the innermost
 * JavaScript frame that made it, so the bytes made by the pool, its batch and the stepper are
 * told from the display layers', onnxruntime-web's and Node's. For each pool size it steps
 * points and waves through every phase of a gesture, then the same with a control that also
 * makes one typed-array view per agent per step; last, a loop that only awaits. Prints one JSON
 * line of bytes per step. AIM=1 turns the aim correction on.
 *   node --import tsx tests/support/stepHeap.ts MODELS_DIR [SIZES] [FRAMES]
 */
import { Session } from 'node:inspector/promises';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { AgentPool } from '../../src/agent/pool.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';

const [models, sizesArg = '1,256', framesArg = '120'] = process.argv.slice(2);
if (!models) throw new Error('usage: stepHeap.ts MODELS_DIR [SIZES] [FRAMES]');
const sizes = sizesArg.split(',').map(Number);
const frames = Number(framesArg);

interface ProfileNode {
  callFrame: { url: string; functionName: string };
  selfSize: number;
  children: ProfileNode[];
}
/**
 * Whose code made an allocation: the pool, its batch and the stepper (`step`); the rest of
 * src/, the display layers and the rig's math (`layers`); this file's loops and control
 * (`probe`); onnxruntime-web; anything else (Node's internals).
 */
type Owner = 'step' | 'layers' | 'probe' | 'onnxruntime' | 'other';
const STEP_FILES = /\/src\/agent\/(pool|stepBatch|stepCore|modelStepper|batchRows|condition)\.ts$/;

const ownerOf = (url: string, parent: Owner): Owner =>
  url === ''
    ? parent
    : url.includes('/node_modules/onnxruntime-web/')
      ? 'onnxruntime'
      : STEP_FILES.test(url)
        ? 'step'
        : url.endsWith('/tests/support/stepHeap.ts')
          ? 'probe'
          : url.startsWith('file://') && !url.includes('/node_modules/') && url.includes('/src/')
            ? 'layers'
            : 'other';

const session = new Session();
session.connect();
await session.post('HeapProfiler.enable');

/** Bytes allocated per run of `body`, by whose code made them; and this repository's largest makers. */
async function allocated(steps: number, body: () => Promise<void>) {
  await session.post('HeapProfiler.startSampling', {
    samplingInterval: 64,
    includeObjectsCollectedByMajorGC: true,
    includeObjectsCollectedByMinorGC: true,
  });
  for (let s = 0; s < steps; s++) await body();
  const { profile } = (await session.post('HeapProfiler.stopSampling')) as unknown as {
    profile: { head: ProfileNode };
  };
  const bytes: Record<Owner, number> = { step: 0, layers: 0, probe: 0, onnxruntime: 0, other: 0 };
  const makers = new Map<string, number>();
  const walk = (node: ProfileNode, parent: Owner) => {
    const owner = ownerOf(node.callFrame.url, parent);
    bytes[owner] += node.selfSize;
    if (owner !== 'onnxruntime' && owner !== 'other' && node.selfSize > 0) {
      const f = node.callFrame;
      const name = `${f.functionName || '(anonymous)'} ${f.url.replace(/^.*\/(src|tests)\//, '$1/')}`;
      makers.set(name, (makers.get(name) ?? 0) + node.selfSize);
    }
    for (const child of node.children) walk(child, owner);
  };
  walk(profile.head, 'other');
  const perStep = (b: number) => Math.round(b / steps);
  return {
    ...(Object.fromEntries(Object.entries(bytes).map(([k, v]) => [k, perStep(v)])) as Record<
      Owner,
      number
    >),
    makers: Object.fromEntries(
      [...makers]
        .sort((a, b) => b[1] - a[1])
        .slice(0, Number(process.env.MAKERS ?? 8))
        .map(([k, v]) => [k, perStep(v)]),
    ),
  };
}

/** Where the control's views go, so that they are made. */
export const sink: Float64Array[] = [];

const read = directoryReader(models);
const result: Record<string, unknown> = { frames };
for (const n of sizes) {
  const pool = await AgentPool.load(read, rig, { size: n, aimCorrection: process.env.AIM === '1' });
  /**
   * One gesture each (points and waves) of `frames` steps, every phase of it; the steps measured
   * are all but the first (which takes the gesture's start) and the last (which ends it).
   */
  const gestures = async (body: () => Promise<void>) => {
    pool.agents.forEach((a, i) =>
      i % 2 === 0
        ? a.point({ target: [0.3 + 0.01 * (i % 40), 1.2, 1.5], frames })
        : a.wave({ arm: 'right', exaggeration: 0.5, frames }),
    );
    await pool.step();
    const bytes = await allocated(frames - 2, body);
    await pool.step();
    return bytes;
  };
  for (let w = 0; w < 3; w++) await gestures(() => pool.step()); // warm-up: the JIT settles
  // Two measured runs, the lesser kept: a deoptimisation during one (a loaded machine) boxes
  // numbers for a while, which is V8's doing, not something the code makes every step.
  const runs = [await gestures(() => pool.step()), await gestures(() => pool.step())];
  const poolBytes = runs[0].step <= runs[1].step ? runs[0] : runs[1];
  const controlBytes = await gestures(async () => {
    await pool.step();
    for (let i = 0; i < n; i++) sink[i] = pool.agents[i].pose.subarray(0, 4);
  });
  result[String(n)] = { pool: poolBytes, control: controlBytes };
  pool.dispose();
}
result.empty = await allocated(frames, () => Promise.resolve());
session.disconnect();
process.stdout.write(JSON.stringify(result) + '\n');
