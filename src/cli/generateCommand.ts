import { renameSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { AgentPool } from '../agent/pool.ts';
import { directoryReader } from '../agent/nodeReader.ts';
import { makeClip } from '../data/clip.ts';
import { toBvh } from '../export/bvh.ts';
import { gestureToGlb } from '../export/gltf.ts';
import { canonicalRig } from '../rig/index.ts';
import type { Arm } from '../rig/objective.ts';
import { UsageError } from './errors.ts';
import { parseVector3 } from './readJson.ts';

export const generateUsage =
  'rlanimate generate --type point|wave [--target=x,y,z] [--arm left|right] [--exaggeration e] [--frames n] [--models DIR] --out FILE.json|FILE.glb|FILE.bvh';

/** Portrays one gesture with the agent and writes it as a clip (JSON) or as BVH. */
export async function generateCommand(argv: string[]): Promise<string> {
  const { values } = parseArgs({
    args: argv,
    options: {
      type: { type: 'string' },
      target: { type: 'string' },
      arm: { type: 'string' },
      exaggeration: { type: 'string', default: '0.5' },
      frames: { type: 'string' },
      models: { type: 'string', default: 'public/models' },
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
  if (values.arm !== undefined && values.arm !== 'left' && values.arm !== 'right')
    throw new UsageError(`--arm must be left or right, not '${values.arm}'`);
  const frames = values.frames === undefined ? undefined : Number(values.frames);
  const rig = canonicalRig;
  let pool: AgentPool;
  try {
    pool = await AgentPool.load(directoryReader(values.models), rig);
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const agent = pool.agents[0];
  try {
    if (values.type === 'point') {
      if (!values.target)
        throw new UsageError('--type point needs --target=x,y,z (root frame, metres)');
      agent.point({
        target: parseVector3(values.target, '--target'),
        arm: values.arm as Arm | undefined,
        frames,
      });
    } else {
      agent.wave({
        arm: (values.arm ?? 'right') as Arm,
        exaggeration: Number(values.exaggeration),
        frames,
      });
    }
  } catch (e) {
    throw new UsageError((e as Error).message);
  }
  const gesture = agent.active!.gesture;
  const poses: Float64Array[] = [];
  while (agent.busy) {
    await pool.step();
    poses.push(Float64Array.from(agent.pose));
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
            }),
          );
  const tmp = `${values.out}.tmp`;
  writeFileSync(tmp, text);
  renameSync(tmp, values.out);
  return JSON.stringify({ out: values.out, frames: poses.length, label });
}
