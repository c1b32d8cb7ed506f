import { strictNumber } from './strictNumber.ts';
import { existsSync, statSync } from 'node:fs';
import { dirname } from 'node:path';
import { parseArgs } from 'node:util';
import { portrayBatch } from '../agent/batchPortrayer.ts';
import { pointGesture } from '../agent/gestureAgent.ts';
import { defaultFrames } from '../agent/manifest.ts';
import { directoryReader } from '../agent/nodeReader.ts';
import { loadModels, type AgentModels } from '../agent/sessions.ts';
import { StyleTable } from '../agent/styles.ts';
import { MAX_FRAMES, makeClip } from '../data/clip.ts';
import { toBvh } from '../export/bvh.ts';
import { gestureToGlb } from '../export/gltf.ts';
import { canonicalRig } from '../rig/index.ts';
import { gestureHead, type Arm, type Gesture } from '../rig/objective.ts';
import { DEFAULT_MODELS_DIR } from './defaultModelsDir.ts';
import { writeFileAtomic } from '../io/atomicWrite.ts';
import { UsageError, fileProblem } from './errors.ts';
import { parseVector3 } from './readJson.ts';

export const generateUsage =
  'rlanimate generate --type point|wave [--target=x,y,z] [--arm left|right] [--exaggeration e] [--frames n] [--style NAME] [--models DIR] --out FILE.json|FILE.glb|FILE.bvh';

/**
 * Portrays one gesture with the agent, from its rest pose and in the named style (the type's
 * default without --style), and writes it as a clip (JSON), as glTF binary or as BVH.
 */
export async function generateCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      type: { type: 'string' },
      target: { type: 'string' },
      arm: { type: 'string' },
      exaggeration: { type: 'string', default: '0.5' },
      frames: { type: 'string' },
      style: { type: 'string' },
      models: { type: 'string', default: DEFAULT_MODELS_DIR },
      out: { type: 'string' },
    },
    strict: true,
  });
  if (!values.out || (values.type !== 'point' && values.type !== 'wave'))
    throw new UsageError(`usage: ${generateUsage}`);
  const extension = /\.(json|bvh|glb)$/i.exec(values.out)?.[1].toLowerCase();
  if (!extension)
    throw new UsageError(`--out ${values.out}: write .json (a clip), .glb (glTF binary) or .bvh`);
  const format = extension as 'json' | 'bvh' | 'glb';
  const folder = dirname(values.out);
  if (!existsSync(folder) || !statSync(folder).isDirectory())
    throw new UsageError(`--out ${values.out}: there is no folder ${folder}`);
  if (values.arm !== undefined && values.arm !== 'left' && values.arm !== 'right')
    throw new UsageError(`--arm must be left or right, not '${values.arm}'`);
  const rig = canonicalRig;
  let models: AgentModels;
  try {
    models = await loadModels(directoryReader(values.models), rig);
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const m = models.manifest;
  const type = values.type;
  const frames = values.frames === undefined ? defaultFrames(m)[type] : strictNumber(values.frames);
  const styleName = values.style ?? m.defaultStyles[type];
  let gesture: Gesture, style: Float32Array;
  try {
    if (type === 'point') {
      if (!values.target)
        throw new UsageError('--type point needs --target=x,y,z (root frame, metres)');
      gesture = pointGesture(
        rig,
        parseVector3(values.target, '--target'),
        values.arm as Arm | undefined,
      );
    } else {
      gesture = {
        type: 'wave',
        arm: (values.arm ?? 'right') as Arm,
        exaggeration: strictNumber(values.exaggeration),
      };
    }
    gestureHead(rig, gesture); // the gesture's own checks, named as such
    style = new StyleTable(m.sizes.style, m.styles, m.defaultStyles).vector(type, styleName);
    if (!Number.isInteger(frames) || frames < 2 || frames > MAX_FRAMES)
      throw new UsageError(
        `--frames must be an integer from 2 to ${MAX_FRAMES}, not ${values.frames}`,
      );
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  let poses: Float64Array[];
  try {
    [{ poses }] = await portrayBatch(models, rig, [{ gesture, frames, style }]);
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const label =
    gesture.type === 'point'
      ? {
          type: 'point' as const,
          arm: gesture.arm,
          target: Array.from(gesture.target) as [number, number, number],
          frames: poses.length,
        }
      : {
          type: 'wave' as const,
          arm: gesture.arm,
          exaggeration: gesture.exaggeration,
          frames: poses.length,
        };
  const text =
    format === 'glb'
      ? new Uint8Array(await gestureToGlb(rig, poses, `rlanimate-${gesture.type}`))
      : format === 'bvh'
        ? toBvh(rig, poses)
        : JSON.stringify(
            makeClip(rig, `generated-${gesture.type}`, poses, label, {
              source: `rlanimate generate (${values.models})`,
              sha256: null,
              importer: 'agent',
              style: 'agent',
              styleGroup: 'agent',
            }),
          );
  try {
    writeFileAtomic(values.out, text);
  } catch (e) {
    const problem = fileProblem(e, values.out);
    throw new UsageError(
      `--out ${values.out}: ${problem ?? `cannot write it (${(e as NodeJS.ErrnoException).code ?? e})`}`,
    );
  }
  return JSON.stringify({ out: values.out, frames: poses.length, label, style: styleName });
}
